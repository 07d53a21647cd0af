#include "commands.h"
int cmd_harmonics(int argc, char **argv) { (void)argc; (void)argv; return 1; }
