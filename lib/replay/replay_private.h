/* Private: the standard measures of a replayed record (replay_measures.c),
 * called by the replay itself (replay.c). */
#ifndef PMM_REPLAY_PRIVATE_H
#define PMM_REPLAY_PRIVATE_H

#include <pmm/replay.h>

#pragma GCC visibility push(hidden)

/* The turn and zig-zag measures of the record's measured and predicted
 * histories, into out (docs/replay: computed the same way from both). */
void sim_replay_measures(const pmm_record *rec, pmm_replay *out);

#pragma GCC visibility pop

#endif
