/* The density of fresh and sea water from the temperature: the UNESCO
 * (1981) one-atmosphere equation of state (Millero and Poisson), the formula
 * behind the ITTC tables of fresh and sea water properties (7.5-02-01-03),
 * so that a campaign states its water temperature and the uncertainty of the
 * temperature becomes an uncertainty of rho through d rho / d t. */
#include <pmm/uncspec.h>

#include <math.h>

/* Pure water (standard mean ocean water), kg/m^3, and its derivative. */
static double smow(double t, double *d)
{
	static const double a[6] = {999.842594, 6.793952e-2, -9.095290e-3, 1.001685e-4,
				    -1.120083e-6, 6.536332e-9};
	double r = 0, dr = 0;
	for (int k = 5; k >= 0; k--) {
		dr = dr * t + r;
		r = r * t + a[k];
	}
	*d = dr;
	return r;
}

int pmm_unc_water_density(double t, double s, double *rho, double *drho_dt)
{
	if (!(t >= 0 && t <= 40) || !(s >= 0 && s <= 42))
		return PMM_ERANGE;
	double dw, rw = smow(t, &dw);
	const double A = 8.24493e-1 - 4.0899e-3 * t + 7.6438e-5 * t * t - 8.2467e-7 * t * t * t +
			 5.3875e-9 * t * t * t * t;
	const double dA = -4.0899e-3 + 2 * 7.6438e-5 * t - 3 * 8.2467e-7 * t * t + 4 * 5.3875e-9 * t * t * t;
	const double B = -5.72466e-3 + 1.0227e-4 * t - 1.6546e-6 * t * t;
	const double dB = 1.0227e-4 - 2 * 1.6546e-6 * t;
	const double C = 4.8314e-4;
	const double s15 = s * sqrt(s);
	if (rho)
		*rho = rw + A * s + B * s15 + C * s * s;
	if (drho_dt)
		*drho_dt = dw + dA * s + dB * s15;
	return PMM_OK;
}
