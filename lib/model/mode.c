/* The test-mode descriptor table (include/pmm/mode.h): the one place that
 * names the modes. docs/design-matrices.md shows the same terms per mode,
 * and tests/test_mode.c checks the two against each other. */
#include <pmm/mode.h>

static const pmm_mode_desc modes[PMM_MODE_COUNT] = {
	{'A', "static drift", 0, 0, PMM_VARIED_DRIFT, PMM_MODE_ROWS_STEADY,
	 "0 n nn vv vvn", "0 n v vn v|v|", "drift"},
	{'B', "static rudder", 0, 0, PMM_VARIED_RUDDER, PMM_MODE_ROWS_STEADY,
	 "0 n nn dd ddn", "0 n d dn d|d| ddd", "rudder"},
	{'C', "pure sway", 1, PMM_MOTION_SWAY, PMM_VARIED_NONE, PMM_MODE_ROWS_CYCLE,
	 "vv", "v v. v|v|", "sway"},
	{'D', "yaw", 1, PMM_MOTION_YAW, PMM_VARIED_NONE, PMM_MODE_ROWS_CYCLE,
	 "rr vr", "r r. r|r| vrr vvr", "yaw"},
	{'E', "combined sway and yaw", 1, PMM_MOTION_SWAY | PMM_MOTION_YAW, PMM_VARIED_NONE,
	 PMM_MODE_ROWS_CYCLE, "vv rr vr", "v r v. r. v|v| r|r| vrr vvr", NULL},
	{'F', "surge", 1, PMM_MOTION_SURGE, PMM_VARIED_NONE, PMM_MODE_ROWS_CYCLE,
	 "u.", "", "surge"},
	{'G', "static drift and rudder", 0, 0, PMM_VARIED_DRIFT_RUDDER, PMM_MODE_ROWS_STEADY,
	 "0 n nn vv vvn dd ddn vd", "0 n v vn v|v| d dn d|d| ddd vvd vdd", "drift"},
	{'H', "rotating arm", 0, 0, PMM_VARIED_YAW_RATE, PMM_MODE_ROWS_STEADY,
	 "rr vr rd", "r r|r| vrr vvr rrd rdd vrd", "arm"},
};

int pmm_mode_index(int mode)
{
	for (int i = 0; i < PMM_MODE_COUNT; i++)
		if (modes[i].letter == mode)
			return i;
	return -1;
}

const pmm_mode_desc *pmm_mode_find(int mode)
{
	int i = pmm_mode_index(mode);
	return i < 0 ? NULL : &modes[i];
}

const pmm_mode_desc *pmm_mode_at(size_t i)
{
	return i < PMM_MODE_COUNT ? &modes[i] : NULL;
}

const char *pmm_mode_name(int mode)
{
	const pmm_mode_desc *d = pmm_mode_find(mode);
	return d ? d->name : NULL;
}

int pmm_mode_is_dynamic(int mode)
{
	const pmm_mode_desc *d = pmm_mode_find(mode);
	return d && d->dynamic;
}

unsigned pmm_mode_motion(int mode)
{
	const pmm_mode_desc *d = pmm_mode_find(mode);
	return d ? d->motion : 0u;
}
