// SGP4/SDP4 from the published algorithm (see sgp4.h). Symbols follow the report's: elements in
// Earth radii and minutes (canonical units), angles in radians. The model is the set of quantities
// the initialisation derives once; an evaluation changes nothing, so one model serves many threads.
#include "cambench/astro/sgp4.h"

#include <cmath>
#include <numbers>
#include <sstream>

#include "cambench/astro/time.h"

namespace cambench {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kDegToRad = kPi / 180.0;

// WGS72, the constants the element sets are fitted with.
constexpr double kMuKm3ps2 = 398600.8;
constexpr double kEarthRadiusKm = 6378.135;
constexpr double kJ2 = 0.001082616;
constexpr double kJ3 = -0.00000253881;
constexpr double kJ4 = -0.00000165597;
constexpr double kJ3OverJ2 = kJ3 / kJ2;
const double kXke = 60.0 / std::sqrt(kEarthRadiusKm * kEarthRadiusKm * kEarthRadiusKm / kMuKm3ps2);
const double kKmpsPerCanonicalVelocity = kEarthRadiusKm * kXke / 60.0;
constexpr double kTwoThirds = 2.0 / 3.0;
constexpr double kMinutesPerDay = 1440.0;

// Greenwich mean sidereal time (IAU 1982) at a UT1 Julian date.
double greenwich_sidereal_time(double jd_ut1) {
  const double centuries = (jd_ut1 - 2451545.0) / 36525.0;
  double seconds = -6.2e-6 * centuries * centuries * centuries + 0.093104 * centuries * centuries +
                   (876600.0 * 3600.0 + 8640184.812866) * centuries + 67310.54841;
  double angle = std::fmod(seconds * kDegToRad / 240.0, kTwoPi);
  if (angle < 0.0) angle += kTwoPi;
  return angle;
}

// The epoch in days from 1949-12-31T00:00 as the reference implementation forms it: the day of the
// year split into month, day, hours, minutes and seconds, joined into a Julian date and then reduced.
// The sum near 2.4e6 days rounds to about 4.7e-10 days (40 us); the verification states were made
// with this rounding, which the sidereal time and the lunar-solar terms see (object 23333, e = 0.97,
// moves 4 mm at its epoch without it). Times are still measured from the exact epoch.
double reference_epoch_days_1950(int year, double day_of_year) {
  const int month_days[12] = {31, is_leap_year(year) ? 29 : 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  const int whole_day = static_cast<int>(std::floor(day_of_year));
  int month = 1, days_before = 0;
  while (whole_day > days_before + month_days[month - 1] && month < 12)
    days_before += month_days[month++ - 1];
  const int day = whole_day - days_before;
  double temp = (day_of_year - whole_day) * 24.0;
  const int hour = static_cast<int>(std::floor(temp));
  temp = (temp - hour) * 60.0;
  const int minute = static_cast<int>(std::floor(temp));
  const double second = (temp - minute) * 60.0;
  double jd = 367.0 * year - std::floor((7 * (year + std::floor((month + 9) / 12.0))) * 0.25) +
              std::floor(275 * month / 9.0) + day + 1721013.5;
  double jd_fraction = (second + minute * 60.0 + hour * 3600.0) / 86400.0;
  if (std::fabs(jd_fraction) > 1.0) {
    const double whole = std::floor(jd_fraction);
    jd += whole;
    jd_fraction -= whole;
  }
  return (jd + jd_fraction) - 2433281.5;
}

}  // namespace

struct Sgp4::Model {
  TwoLineElementSet tle;
  Sgp4Mode mode = Sgp4Mode::kImproved;
  bool deep_space = false;
  bool simplified = false;  // perigee below 220 km: drop the higher-order drag terms

  // Mean elements at epoch.
  double bstar = 0, ecco = 0, argpo = 0, inclo = 0, mo = 0, nodeo = 0;
  double no_unkozai = 0;  // Brouwer mean motion, rad/min
  double epoch_days_1950 = 0, gsto = 0;

  // Near-earth secular and drag coefficients.
  double aycof = 0, con41 = 0, cc1 = 0, cc4 = 0, cc5 = 0, d2 = 0, d3 = 0, d4 = 0, delmo = 0, eta = 0;
  double argpdot = 0, omgcof = 0, sinmao = 0, t2cof = 0, t3cof = 0, t4cof = 0, t5cof = 0;
  double x1mth2 = 0, x7thm1 = 0, mdot = 0, nodedot = 0, xlcof = 0, xmcof = 0, nodecf = 0;

  // Deep space: lunar-solar periodic coefficients.
  double e3 = 0, ee2 = 0, peo = 0, pgho = 0, pho = 0, pinco = 0, plo = 0;
  double se2 = 0, se3 = 0, sgh2 = 0, sgh3 = 0, sgh4 = 0, sh2 = 0, sh3 = 0, si2 = 0, si3 = 0;
  double sl2 = 0, sl3 = 0, sl4 = 0, xgh2 = 0, xgh3 = 0, xgh4 = 0, xh2 = 0, xh3 = 0;
  double xi2 = 0, xi3 = 0, xl2 = 0, xl3 = 0, xl4 = 0, zmol = 0, zmos = 0;
  // Deep space: secular rates and resonance terms.
  int resonance = 0;  // 0 none, 1 one-day (geosynchronous), 2 half-day (Molniya)
  double dedt = 0, didt = 0, dmdt = 0, dnodt = 0, domdt = 0;
  double d2201 = 0, d2211 = 0, d3210 = 0, d3222 = 0, d4410 = 0, d4422 = 0;
  double d5220 = 0, d5232 = 0, d5421 = 0, d5433 = 0;
  double del1 = 0, del2 = 0, del3 = 0, xfact = 0, xlamo = 0;

  explicit Model(const TwoLineElementSet& elements, Sgp4Mode operation_mode);
  Sgp4State evaluate(double minutes) const;

 private:
  struct LunarSolarTerms;
  void initialise_deep_space(double eccsq, double cosim, double sinim, double xpidot);
  void add_periodics(double t, double& ep, double& inclp, double& nodep, double& argpp, double& mp) const;
  void secular_deep_space(double t, double& em, double& argpm, double& inclm, double& mm, double& nodem,
                          double& nm) const;
};

// The terms that the Sun's and the Moon's perturbations share (the report's DSCOM): direction cosines
// of each body's orbit against the object's and their products.
struct Sgp4::Model::LunarSolarTerms {
  double s1, s2, s3, s4, s5, ss1, ss2, ss3, ss4, ss5;
  double sz1, sz3, sz11, sz13, sz21, sz23, sz31, sz33;
  double z1, z3, z11, z13, z21, z23, z31, z33;
};

Sgp4::Model::Model(const TwoLineElementSet& elements, Sgp4Mode operation_mode)
    : tle(elements), mode(operation_mode) {
  const double rev_per_day_to_rad_per_min = kTwoPi / kMinutesPerDay;
  const double no_kozai = tle.mean_motion_rev_per_day * rev_per_day_to_rad_per_min;
  bstar = tle.bstar_per_earth_radius;
  ecco = tle.eccentricity;
  argpo = tle.argument_of_perigee_deg * kDegToRad;
  inclo = tle.inclination_deg * kDegToRad;
  mo = tle.mean_anomaly_deg * kDegToRad;
  nodeo = tle.raan_deg * kDegToRad;
  epoch_days_1950 = reference_epoch_days_1950(tle.epoch_year, tle.epoch_day_of_year);

  // Recover the Brouwer mean motion from the Kozai one the element set holds.
  const double eccsq = ecco * ecco;
  const double omeosq = 1.0 - eccsq;
  const double rteosq = std::sqrt(omeosq);
  const double cosio = std::cos(inclo);
  const double cosio2 = cosio * cosio;
  const double ak = std::pow(kXke / no_kozai, kTwoThirds);
  const double d1 = 0.75 * kJ2 * (3.0 * cosio2 - 1.0) / (rteosq * omeosq);
  double del = d1 / (ak * ak);
  const double adel = ak * (1.0 - del * del - del * (1.0 / 3.0 + 134.0 * del * del / 81.0));
  del = d1 / (adel * adel);
  no_unkozai = no_kozai / (1.0 + del);
  const double ao = std::pow(kXke / no_unkozai, kTwoThirds);
  const double sinio = std::sin(inclo);
  const double po = ao * omeosq;
  const double con42 = 1.0 - 5.0 * cosio2;
  con41 = -con42 - cosio2 - cosio2;
  const double posq = po * po;
  const double rp = ao * (1.0 - ecco);

  if (mode == Sgp4Mode::kAfspc) {
    // AFSPC's sidereal time: a fit from 1970 in its own constants.
    const double ts70 = epoch_days_1950 - 7305.0;
    const double ds70 = std::floor(ts70 + 1.0e-8);
    const double tfrac = ts70 - ds70;
    const double c1 = 1.72027916940703639e-2;
    const double thgr70 = 1.7321343856509374;
    const double fk5r = 5.07551419432269442e-15;
    gsto = std::fmod(thgr70 + c1 * ds70 + (c1 + kTwoPi) * tfrac + ts70 * ts70 * fk5r, kTwoPi);
    if (gsto < 0.0) gsto += kTwoPi;
  } else {
    gsto = greenwich_sidereal_time(epoch_days_1950 + 2433281.5);
  }

  simplified = rp < 220.0 / kEarthRadiusKm + 1.0;
  // The atmosphere's density parameters s and (q0 - s)^4, lowered for perigees under 156 km.
  double sfour = 78.0 / kEarthRadiusKm + 1.0;
  double qzms24 = std::pow((120.0 - 78.0) / kEarthRadiusKm, 4.0);
  const double perigee_km = (rp - 1.0) * kEarthRadiusKm;
  if (perigee_km < 156.0) {
    sfour = perigee_km < 98.0 ? 20.0 : perigee_km - 78.0;
    qzms24 = std::pow((120.0 - sfour) / kEarthRadiusKm, 4.0);
    sfour = sfour / kEarthRadiusKm + 1.0;
  }
  const double pinvsq = 1.0 / posq;
  const double tsi = 1.0 / (ao - sfour);
  eta = ao * ecco * tsi;
  const double etasq = eta * eta;
  const double eeta = ecco * eta;
  const double psisq = std::fabs(1.0 - etasq);
  const double coef = qzms24 * std::pow(tsi, 4.0);
  const double coef1 = coef / std::pow(psisq, 3.5);
  const double cc2 = coef1 * no_unkozai *
                     (ao * (1.0 + 1.5 * etasq + eeta * (4.0 + etasq)) +
                      0.375 * kJ2 * tsi / psisq * con41 * (8.0 + 3.0 * etasq * (8.0 + etasq)));
  cc1 = bstar * cc2;
  const double cc3 = ecco > 1.0e-4 ? -2.0 * coef * tsi * kJ3OverJ2 * no_unkozai * sinio / ecco : 0.0;
  x1mth2 = 1.0 - cosio2;
  cc4 = 2.0 * no_unkozai * coef1 * ao * omeosq *
        (eta * (2.0 + 0.5 * etasq) + ecco * (0.5 + 2.0 * etasq) -
         kJ2 * tsi / (ao * psisq) *
             (-3.0 * con41 * (1.0 - 2.0 * eeta + etasq * (1.5 - 0.5 * eeta)) +
              0.75 * x1mth2 * (2.0 * etasq - eeta * (1.0 + etasq)) * std::cos(2.0 * argpo)));
  cc5 = 2.0 * coef1 * ao * omeosq * (1.0 + 2.75 * (etasq + eeta) + eeta * etasq);
  const double cosio4 = cosio2 * cosio2;
  const double temp1 = 1.5 * kJ2 * pinvsq * no_unkozai;
  const double temp2 = 0.5 * temp1 * kJ2 * pinvsq;
  const double temp3 = -0.46875 * kJ4 * pinvsq * pinvsq * no_unkozai;
  mdot = no_unkozai + 0.5 * temp1 * rteosq * con41 +
         0.0625 * temp2 * rteosq * (13.0 - 78.0 * cosio2 + 137.0 * cosio4);
  argpdot = -0.5 * temp1 * con42 + 0.0625 * temp2 * (7.0 - 114.0 * cosio2 + 395.0 * cosio4) +
            temp3 * (3.0 - 36.0 * cosio2 + 49.0 * cosio4);
  const double xhdot1 = -temp1 * cosio;
  nodedot = xhdot1 + (0.5 * temp2 * (4.0 - 19.0 * cosio2) + 2.0 * temp3 * (3.0 - 7.0 * cosio2)) * cosio;
  const double xpidot = argpdot + nodedot;
  omgcof = bstar * cc3 * std::cos(argpo);
  xmcof = ecco > 1.0e-4 ? -kTwoThirds * coef * bstar / eeta : 0.0;
  nodecf = 3.5 * omeosq * xhdot1 * cc1;
  t2cof = 1.5 * cc1;
  // The report's guard against the division by 1 + cos(i) for retrograde equatorial orbits.
  const double one_plus_cosio = std::fabs(cosio + 1.0) > 1.5e-12 ? 1.0 + cosio : 1.5e-12;
  xlcof = -0.25 * kJ3OverJ2 * sinio * (3.0 + 5.0 * cosio) / one_plus_cosio;
  aycof = -0.5 * kJ3OverJ2 * sinio;
  delmo = std::pow(1.0 + eta * std::cos(mo), 3.0);
  sinmao = std::sin(mo);
  x7thm1 = 7.0 * cosio2 - 1.0;

  if (kTwoPi / no_unkozai >= 225.0) {
    deep_space = true;
    simplified = true;
    initialise_deep_space(eccsq, cosio, sinio, xpidot);
  }

  if (!simplified) {
    const double cc1sq = cc1 * cc1;
    d2 = 4.0 * ao * tsi * cc1sq;
    const double temp = d2 * tsi * cc1 / 3.0;
    d3 = (17.0 * ao + sfour) * temp;
    d4 = 0.5 * temp * ao * tsi * (221.0 * ao + 31.0 * sfour) * cc1;
    t3cof = d2 + 2.0 * cc1sq;
    t4cof = 0.25 * (3.0 * d3 + cc1 * (12.0 * d2 + 10.0 * cc1sq));
    t5cof = 0.2 * (3.0 * d4 + 12.0 * cc1 * d3 + 6.0 * d2 * d2 + 15.0 * cc1sq * (2.0 * d2 + cc1sq));
  }
}

void Sgp4::Model::initialise_deep_space(double eccsq, double cosim, double sinim, double xpidot) {
  // --- Lunar and solar terms at epoch (DSCOM).
  constexpr double zes = 0.01675, zel = 0.05490;
  constexpr double c1ss = 2.9864797e-6, c1l = 4.7968065e-7;
  constexpr double zsinis = 0.39785416, zcosis = 0.91744867;
  constexpr double zcosgs = 0.1945905, zsings = -0.98088458;
  const double nm = no_unkozai;
  const double em = ecco;
  const double snodm = std::sin(nodeo), cnodm = std::cos(nodeo);
  const double sinomm = std::sin(argpo), cosomm = std::cos(argpo);
  const double emsq = em * em;
  const double betasq = 1.0 - emsq;
  const double rtemsq = std::sqrt(betasq);

  const double day = epoch_days_1950 + 18261.5;
  const double xnodce = std::fmod(4.5236020 - 9.2422029e-4 * day, kTwoPi);
  const double stem = std::sin(xnodce), ctem = std::cos(xnodce);
  const double zcosil = 0.91375164 - 0.03568096 * ctem;
  const double zsinil = std::sqrt(1.0 - zcosil * zcosil);
  const double zsinhl = 0.089683511 * stem / zsinil;
  const double zcoshl = std::sqrt(1.0 - zsinhl * zsinhl);
  const double gam = 5.8351514 + 0.0019443680 * day;
  double zx = 0.39785416 * stem / zsinil;
  const double zy = zcoshl * ctem + 0.91744867 * zsinhl * stem;
  zx = gam + std::atan2(zx, zy) - xnodce;
  const double zcosgl = std::cos(zx), zsingl = std::sin(zx);

  LunarSolarTerms w{};
  // The first pass is the Sun's, the second the Moon's.
  double zcosg = zcosgs, zsing = zsings, zcosi = zcosis, zsini = zsinis;
  double zcosh = cnodm, zsinh = snodm, cc = c1ss;
  const double xnoi = 1.0 / nm;
  double z2 = 0, z12 = 0, z22 = 0, z32 = 0, s6 = 0, s7 = 0;
  double sz2 = 0, sz12 = 0, sz22 = 0, sz32 = 0, ss6 = 0, ss7 = 0;
  for (int body = 0; body < 2; ++body) {
    const double a1 = zcosg * zcosh + zsing * zcosi * zsinh;
    const double a3 = -zsing * zcosh + zcosg * zcosi * zsinh;
    const double a7 = -zcosg * zsinh + zsing * zcosi * zcosh;
    const double a8 = zsing * zsini;
    const double a9 = zsing * zsinh + zcosg * zcosi * zcosh;
    const double a10 = zcosg * zsini;
    const double a2 = cosim * a7 + sinim * a8;
    const double a4 = cosim * a9 + sinim * a10;
    const double a5 = -sinim * a7 + cosim * a8;
    const double a6 = -sinim * a9 + cosim * a10;
    const double x1 = a1 * cosomm + a2 * sinomm;
    const double x2 = a3 * cosomm + a4 * sinomm;
    const double x3 = -a1 * sinomm + a2 * cosomm;
    const double x4 = -a3 * sinomm + a4 * cosomm;
    const double x5 = a5 * sinomm;
    const double x6 = a6 * sinomm;
    const double x7 = a5 * cosomm;
    const double x8 = a6 * cosomm;
    w.z31 = 12.0 * x1 * x1 - 3.0 * x3 * x3;
    z32 = 24.0 * x1 * x2 - 6.0 * x3 * x4;
    w.z33 = 12.0 * x2 * x2 - 3.0 * x4 * x4;
    w.z1 = 3.0 * (a1 * a1 + a2 * a2) + w.z31 * emsq;
    z2 = 6.0 * (a1 * a3 + a2 * a4) + z32 * emsq;
    w.z3 = 3.0 * (a3 * a3 + a4 * a4) + w.z33 * emsq;
    w.z11 = -6.0 * a1 * a5 + emsq * (-24.0 * x1 * x7 - 6.0 * x3 * x5);
    z12 = -6.0 * (a1 * a6 + a3 * a5) + emsq * (-24.0 * (x2 * x7 + x1 * x8) - 6.0 * (x3 * x6 + x4 * x5));
    w.z13 = -6.0 * a3 * a6 + emsq * (-24.0 * x2 * x8 - 6.0 * x4 * x6);
    w.z21 = 6.0 * a2 * a5 + emsq * (24.0 * x1 * x5 - 6.0 * x3 * x7);
    z22 = 6.0 * (a4 * a5 + a2 * a6) + emsq * (24.0 * (x2 * x5 + x1 * x6) - 6.0 * (x4 * x7 + x3 * x8));
    w.z23 = 6.0 * a4 * a6 + emsq * (24.0 * x2 * x6 - 6.0 * x4 * x8);
    w.z1 = w.z1 + w.z1 + betasq * w.z31;
    z2 = z2 + z2 + betasq * z32;
    w.z3 = w.z3 + w.z3 + betasq * w.z33;
    w.s3 = cc * xnoi;
    w.s2 = -0.5 * w.s3 / rtemsq;
    w.s4 = w.s3 * rtemsq;
    w.s1 = -15.0 * em * w.s4;
    w.s5 = x1 * x3 + x2 * x4;
    s6 = x2 * x3 + x1 * x4;
    s7 = x2 * x4 - x1 * x3;
    if (body == 0) {
      w.ss1 = w.s1, w.ss2 = w.s2, w.ss3 = w.s3, w.ss4 = w.s4, w.ss5 = w.s5, ss6 = s6, ss7 = s7;
      w.sz1 = w.z1, sz2 = z2, w.sz3 = w.z3, w.sz11 = w.z11, sz12 = z12, w.sz13 = w.z13;
      w.sz21 = w.z21, sz22 = z22, w.sz23 = w.z23, w.sz31 = w.z31, sz32 = z32, w.sz33 = w.z33;
      zcosg = zcosgl, zsing = zsingl, zcosi = zcosil, zsini = zsinil;
      zcosh = zcoshl * cnodm + zsinhl * snodm;
      zsinh = snodm * zcoshl - cnodm * zsinhl;
      cc = c1l;
    }
  }
  zmol = std::fmod(4.7199672 + 0.22997150 * day - gam, kTwoPi);
  zmos = std::fmod(6.2565837 + 0.017201977 * day, kTwoPi);
  // Solar periodic coefficients.
  se2 = 2.0 * w.ss1 * ss6;
  se3 = 2.0 * w.ss1 * ss7;
  si2 = 2.0 * w.ss2 * sz12;
  si3 = 2.0 * w.ss2 * (w.sz13 - w.sz11);
  sl2 = -2.0 * w.ss3 * sz2;
  sl3 = -2.0 * w.ss3 * (w.sz3 - w.sz1);
  sl4 = -2.0 * w.ss3 * (-21.0 - 9.0 * emsq) * zes;
  sgh2 = 2.0 * w.ss4 * sz32;
  sgh3 = 2.0 * w.ss4 * (w.sz33 - w.sz31);
  sgh4 = -18.0 * w.ss4 * zes;
  sh2 = -2.0 * w.ss2 * sz22;
  sh3 = -2.0 * w.ss2 * (w.sz23 - w.sz21);
  // Lunar periodic coefficients.
  ee2 = 2.0 * w.s1 * s6;
  e3 = 2.0 * w.s1 * s7;
  xi2 = 2.0 * w.s2 * z12;
  xi3 = 2.0 * w.s2 * (w.z13 - w.z11);
  xl2 = -2.0 * w.s3 * z2;
  xl3 = -2.0 * w.s3 * (w.z3 - w.z1);
  xl4 = -2.0 * w.s3 * (-21.0 - 9.0 * emsq) * zel;
  xgh2 = 2.0 * w.s4 * z32;
  xgh3 = 2.0 * w.s4 * (w.z33 - w.z31);
  xgh4 = -18.0 * w.s4 * zel;
  xh2 = -2.0 * w.s2 * z22;
  xh3 = -2.0 * w.s2 * (w.z23 - w.z21);
  // The periodics at epoch (peo ... pho) are zero: the report subtracts them from later values only
  // after setting them so.

  // --- Secular rates and resonances (DSINIT).
  constexpr double q22 = 1.7891679e-6, q31 = 2.1460748e-6, q33 = 2.2123015e-7;
  constexpr double root22 = 1.7891679e-6, root44 = 7.3636953e-9, root54 = 2.1765803e-9;
  constexpr double rptim = 4.37526908801129966e-3;  // Earth's rotation, rad/min
  constexpr double root32 = 3.7393792e-7, root52 = 1.1428639e-7;
  constexpr double znl = 1.5835218e-4, zns = 1.19459e-5;

  resonance = 0;
  if (nm < 0.0052359877 && nm > 0.0034906585) resonance = 1;
  if (nm >= 8.26e-3 && nm <= 9.24e-3 && em >= 0.5) resonance = 2;

  const double ses = w.ss1 * zns * w.ss5;
  const double sis = w.ss2 * zns * (w.sz11 + w.sz13);
  const double sls = -zns * w.ss3 * (w.sz1 + w.sz3 - 14.0 - 6.0 * emsq);
  const double sghs = w.ss4 * zns * (w.sz31 + w.sz33 - 6.0);
  double shs = -zns * w.ss2 * (w.sz21 + w.sz23);
  // Near-equatorial orbits: the node's rate is not defined.
  const bool near_equatorial = inclo < 5.2359877e-2 || inclo > kPi - 5.2359877e-2;
  if (near_equatorial) shs = 0.0;
  if (sinim != 0.0) shs /= sinim;
  const double sgs = sghs - cosim * shs;

  dedt = ses + w.s1 * znl * w.s5;
  didt = sis + w.s2 * znl * (w.z11 + w.z13);
  dmdt = sls - znl * w.s3 * (w.z1 + w.z3 - 14.0 - 6.0 * emsq);
  const double sghl = w.s4 * znl * (w.z31 + w.z33 - 6.0);
  double shll = -znl * w.s2 * (w.z21 + w.z23);
  if (near_equatorial) shll = 0.0;
  domdt = sgs + sghl;
  dnodt = shs;
  if (sinim != 0.0) {
    domdt -= cosim / sinim * shll;
    dnodt += shll / sinim;
  }
  if (resonance == 0) return;

  const double theta = std::fmod(gsto, kTwoPi);
  const double aonv = std::pow(nm / kXke, kTwoThirds);
  if (resonance == 2) {
    // Half-day resonance: the report's fits of the eccentricity functions use the epoch's values.
    const double cosisq = cosim * cosim;
    const double e = ecco;
    const double esq = eccsq;
    const double eoc = e * esq;
    const double g201 = -0.306 - (e - 0.64) * 0.440;
    double g211, g310, g322, g410, g422, g520, g521, g532, g533;
    if (e <= 0.65) {
      g211 = 3.616 - 13.2470 * e + 16.2900 * esq;
      g310 = -19.302 + 117.3900 * e - 228.4190 * esq + 156.5910 * eoc;
      g322 = -18.9068 + 109.7927 * e - 214.6334 * esq + 146.5816 * eoc;
      g410 = -41.122 + 242.6940 * e - 471.0940 * esq + 313.9530 * eoc;
      g422 = -146.407 + 841.8800 * e - 1629.014 * esq + 1083.4350 * eoc;
      g520 = -532.114 + 3017.977 * e - 5740.032 * esq + 3708.2760 * eoc;
    } else {
      g211 = -72.099 + 331.819 * e - 508.738 * esq + 266.724 * eoc;
      g310 = -346.844 + 1582.851 * e - 2415.925 * esq + 1246.113 * eoc;
      g322 = -342.585 + 1554.908 * e - 2366.899 * esq + 1215.972 * eoc;
      g410 = -1052.797 + 4758.686 * e - 7193.992 * esq + 3651.957 * eoc;
      g422 = -3581.690 + 16178.110 * e - 24462.770 * esq + 12422.520 * eoc;
      g520 = e > 0.715 ? -5149.66 + 29936.92 * e - 54087.36 * esq + 31324.56 * eoc
                       : 1464.74 - 4664.75 * e + 3763.64 * esq;
    }
    if (e < 0.7) {
      g533 = -919.22770 + 4988.6100 * e - 9064.7700 * esq + 5542.21 * eoc;
      g521 = -822.71072 + 4568.6173 * e - 8491.4146 * esq + 5337.524 * eoc;
      g532 = -853.66600 + 4690.2500 * e - 8624.7700 * esq + 5341.4 * eoc;
    } else {
      g533 = -37995.780 + 161616.52 * e - 229838.20 * esq + 109377.94 * eoc;
      g521 = -51752.104 + 218913.95 * e - 309468.16 * esq + 146349.42 * eoc;
      g532 = -40023.880 + 170470.89 * e - 242699.48 * esq + 115605.82 * eoc;
    }
    const double sini2 = sinim * sinim;
    const double f220 = 0.75 * (1.0 + 2.0 * cosim + cosisq);
    const double f221 = 1.5 * sini2;
    const double f321 = 1.875 * sinim * (1.0 - 2.0 * cosim - 3.0 * cosisq);
    const double f322 = -1.875 * sinim * (1.0 + 2.0 * cosim - 3.0 * cosisq);
    const double f441 = 35.0 * sini2 * f220;
    const double f442 = 39.3750 * sini2 * sini2;
    const double f522 =
        9.84375 * sinim *
        (sini2 * (1.0 - 2.0 * cosim - 5.0 * cosisq) + 0.33333333 * (-2.0 + 4.0 * cosim + 6.0 * cosisq));
    const double f523 = sinim * (4.92187512 * sini2 * (-2.0 - 4.0 * cosim + 10.0 * cosisq) +
                                 6.56250012 * (1.0 + 2.0 * cosim - 3.0 * cosisq));
    const double f542 =
        29.53125 * sinim * (2.0 - 8.0 * cosim + cosisq * (-12.0 + 8.0 * cosim + 10.0 * cosisq));
    const double f543 =
        29.53125 * sinim * (-2.0 - 8.0 * cosim + cosisq * (12.0 + 8.0 * cosim - 10.0 * cosisq));
    const double xno2 = nm * nm;
    const double ainv2 = aonv * aonv;
    double temp1 = 3.0 * xno2 * ainv2;
    double temp = temp1 * root22;
    d2201 = temp * f220 * g201;
    d2211 = temp * f221 * g211;
    temp1 *= aonv;
    temp = temp1 * root32;
    d3210 = temp * f321 * g310;
    d3222 = temp * f322 * g322;
    temp1 *= aonv;
    temp = 2.0 * temp1 * root44;
    d4410 = temp * f441 * g410;
    d4422 = temp * f442 * g422;
    temp1 *= aonv;
    temp = temp1 * root52;
    d5220 = temp * f522 * g520;
    d5232 = temp * f523 * g532;
    temp = 2.0 * temp1 * root54;
    d5421 = temp * f542 * g521;
    d5433 = temp * f543 * g533;
    xlamo = std::fmod(mo + nodeo + nodeo - theta - theta, kTwoPi);
    xfact = mdot + dmdt + 2.0 * (nodedot + dnodt - rptim) - no_unkozai;
  } else {
    // One-day resonance (geosynchronous).
    const double g200 = 1.0 + emsq * (-2.5 + 0.8125 * emsq);
    const double g310 = 1.0 + 2.0 * emsq;
    const double g300 = 1.0 + emsq * (-6.0 + 6.60937 * emsq);
    const double f220 = 0.75 * (1.0 + cosim) * (1.0 + cosim);
    const double f311 = 0.9375 * sinim * sinim * (1.0 + 3.0 * cosim) - 0.75 * (1.0 + cosim);
    double f330 = 1.0 + cosim;
    f330 = 1.875 * f330 * f330 * f330;
    const double base = 3.0 * nm * nm * aonv * aonv;
    del2 = 2.0 * base * f220 * g200 * q22;
    del3 = 3.0 * base * f330 * g300 * q33 * aonv;
    del1 = base * f311 * g310 * q31 * aonv;
    xlamo = std::fmod(mo + nodeo + argpo - theta, kTwoPi);
    xfact = mdot + xpidot - rptim + dmdt + domdt + dnodt - no_unkozai;
  }
}

// Lunar-solar periodics (DPPER) applied to the elements at t minutes.
void Sgp4::Model::add_periodics(double t, double& ep, double& inclp, double& nodep, double& argpp,
                                double& mp) const {
  constexpr double zns = 1.19459e-5, zes = 0.01675, znl = 1.5835218e-4, zel = 0.05490;
  double zm = zmos + zns * t;
  double zf = zm + 2.0 * zes * std::sin(zm);
  double sinzf = std::sin(zf);
  double f2 = 0.5 * sinzf * sinzf - 0.25;
  double f3 = -0.5 * sinzf * std::cos(zf);
  const double ses = se2 * f2 + se3 * f3;
  const double sis = si2 * f2 + si3 * f3;
  const double sls = sl2 * f2 + sl3 * f3 + sl4 * sinzf;
  const double sghs = sgh2 * f2 + sgh3 * f3 + sgh4 * sinzf;
  const double shs = sh2 * f2 + sh3 * f3;
  zm = zmol + znl * t;
  zf = zm + 2.0 * zel * std::sin(zm);
  sinzf = std::sin(zf);
  f2 = 0.5 * sinzf * sinzf - 0.25;
  f3 = -0.5 * sinzf * std::cos(zf);
  const double sel = ee2 * f2 + e3 * f3;
  const double sil = xi2 * f2 + xi3 * f3;
  const double sll = xl2 * f2 + xl3 * f3 + xl4 * sinzf;
  const double sghl = xgh2 * f2 + xgh3 * f3 + xgh4 * sinzf;
  const double shll = xh2 * f2 + xh3 * f3;
  const double pe = ses + sel - peo;
  const double pinc = sis + sil - pinco;
  const double pl = sls + sll - plo;
  double pgh = sghs + sghl - pgho;
  double ph = shs + shll - pho;

  inclp += pinc;
  ep += pe;
  const double sinip = std::sin(inclp), cosip = std::cos(inclp);
  if (inclp >= 0.2) {
    ph /= sinip;
    pgh -= cosip * ph;
    argpp += pgh;
    nodep += ph;
    mp += pl;
    return;
  }
  // Lyddane's modification for low inclinations: perturb the node through its direction cosines.
  const double sinop = std::sin(nodep), cosop = std::cos(nodep);
  double alfdp = sinip * sinop;
  double betdp = sinip * cosop;
  alfdp += ph * cosop + pinc * cosip * sinop;
  betdp += -ph * sinop + pinc * cosip * cosop;
  nodep = std::fmod(nodep, kTwoPi);
  if (nodep < 0.0 && mode == Sgp4Mode::kAfspc) nodep += kTwoPi;
  double xls = mp + argpp + cosip * nodep;
  xls += pl + pgh - pinc * nodep * sinip;
  const double xnoh = nodep;
  nodep = std::atan2(alfdp, betdp);
  if (nodep < 0.0 && mode == Sgp4Mode::kAfspc) nodep += kTwoPi;
  if (std::fabs(xnoh - nodep) > kPi) nodep += nodep < xnoh ? kTwoPi : -kTwoPi;
  mp += pl;
  argpp = xls - mp - cosip * nodep;
}

// Deep-space secular effects and the resonance integration (DSPACE). The report integrates the
// resonant mean motion and longitude with fixed 720-minute Euler-Maclaurin steps from epoch; starting
// from epoch on every call gives exactly the states its cached integrator gives.
void Sgp4::Model::secular_deep_space(double t, double& em, double& argpm, double& inclm, double& mm,
                                     double& nodem, double& nm) const {
  constexpr double fasx2 = 0.13130908, fasx4 = 2.8843198, fasx6 = 0.37448087;
  constexpr double g22 = 5.7686396, g32 = 0.95240898, g44 = 1.8014998, g52 = 1.0508330, g54 = 4.4108898;
  constexpr double rptim = 4.37526908801129966e-3;
  constexpr double stepp = 720.0, stepn = -720.0, step2 = 259200.0;

  const double theta = std::fmod(gsto + t * rptim, kTwoPi);
  em += dedt * t;
  inclm += didt * t;
  argpm += domdt * t;
  nodem += dnodt * t;
  mm += dmdt * t;
  if (resonance == 0) return;

  double atime = 0.0;
  double xni = no_unkozai;
  double xli = xlamo;
  const double delt = t > 0.0 ? stepp : stepn;
  double xndt = 0.0, xldot = 0.0, xnddt = 0.0, ft = 0.0;
  for (;;) {
    if (resonance != 2) {
      xndt = del1 * std::sin(xli - fasx2) + del2 * std::sin(2.0 * (xli - fasx4)) +
             del3 * std::sin(3.0 * (xli - fasx6));
      xldot = xni + xfact;
      xnddt = del1 * std::cos(xli - fasx2) + 2.0 * del2 * std::cos(2.0 * (xli - fasx4)) +
              3.0 * del3 * std::cos(3.0 * (xli - fasx6));
      xnddt *= xldot;
    } else {
      const double xomi = argpo + argpdot * atime;
      const double x2omi = xomi + xomi;
      const double x2li = xli + xli;
      xndt = d2201 * std::sin(x2omi + xli - g22) + d2211 * std::sin(xli - g22) +
             d3210 * std::sin(xomi + xli - g32) + d3222 * std::sin(-xomi + xli - g32) +
             d4410 * std::sin(x2omi + x2li - g44) + d4422 * std::sin(x2li - g44) +
             d5220 * std::sin(xomi + xli - g52) + d5232 * std::sin(-xomi + xli - g52) +
             d5421 * std::sin(xomi + x2li - g54) + d5433 * std::sin(-xomi + x2li - g54);
      xldot = xni + xfact;
      xnddt = d2201 * std::cos(x2omi + xli - g22) + d2211 * std::cos(xli - g22) +
              d3210 * std::cos(xomi + xli - g32) + d3222 * std::cos(-xomi + xli - g32) +
              d5220 * std::cos(xomi + xli - g52) + d5232 * std::cos(-xomi + xli - g52) +
              2.0 * (d4410 * std::cos(x2omi + x2li - g44) + d4422 * std::cos(x2li - g44) +
                     d5421 * std::cos(xomi + x2li - g54) + d5433 * std::cos(-xomi + x2li - g54));
      xnddt *= xldot;
    }
    if (std::fabs(t - atime) < stepp) {
      ft = t - atime;
      break;
    }
    xli += xldot * delt + xndt * step2;
    xni += xndt * delt + xnddt * step2;
    atime += delt;
  }
  nm = xni + xndt * ft + xnddt * ft * ft * 0.5;
  const double xl = xli + xldot * ft + xndt * ft * ft * 0.5;
  if (resonance != 1) {
    mm = xl - 2.0 * nodem + 2.0 * theta;
  } else {
    mm = xl - nodem - argpm + theta;
  }
}

Sgp4State Sgp4::Model::evaluate(double t) const {
  Sgp4State out;
  if (!(std::fabs(t) <= kMaxSgp4Minutes)) {
    out.error_code = static_cast<int>(Sgp4ErrorCode::kTimeOutOfRange);
    return out;
  }
  // Secular gravity and atmospheric drag.
  const double xmdf = mo + mdot * t;
  const double argpdf = argpo + argpdot * t;
  const double nodedf = nodeo + nodedot * t;
  double argpm = argpdf;
  double mm = xmdf;
  const double t2 = t * t;
  double nodem = nodedf + nodecf * t2;
  double tempa = 1.0 - cc1 * t;
  double tempe = bstar * cc4 * t;
  double templ = t2cof * t2;
  if (!simplified) {
    const double delomg = omgcof * t;
    const double delmtemp = 1.0 + eta * std::cos(xmdf);
    const double delm = xmcof * (delmtemp * delmtemp * delmtemp - delmo);
    const double temp = delomg + delm;
    mm = xmdf + temp;
    argpm = argpdf - temp;
    const double t3 = t2 * t;
    const double t4 = t3 * t;
    tempa = tempa - d2 * t2 - d3 * t3 - d4 * t4;
    tempe = tempe + bstar * cc5 * (std::sin(mm) - sinmao);
    templ = templ + t3cof * t3 + t4 * (t4cof + t * t5cof);
  }
  double nm = no_unkozai;
  double em = ecco;
  double inclm = inclo;
  if (deep_space) secular_deep_space(t, em, argpm, inclm, mm, nodem, nm);
  if (nm <= 0.0) {
    out.error_code = static_cast<int>(Sgp4ErrorCode::kMeanMotion);
    return out;
  }
  const double am = std::pow(kXke / nm, kTwoThirds) * tempa * tempa;
  nm = kXke / std::pow(am, 1.5);
  em -= tempe;
  if (em >= 1.0 || em < -0.001) {
    out.error_code = static_cast<int>(Sgp4ErrorCode::kMeanEccentricity);
    return out;
  }
  if (em < 1.0e-6) em = 1.0e-6;  // the report's guard against dividing by a zero eccentricity
  mm += no_unkozai * templ;
  double xlm = mm + argpm + nodem;
  nodem = std::fmod(nodem, kTwoPi);
  argpm = std::fmod(argpm, kTwoPi);
  xlm = std::fmod(xlm, kTwoPi);
  mm = std::fmod(xlm - argpm - nodem, kTwoPi);

  // Lunar-solar periodics.
  double ep = em, xincp = inclm, argpp = argpm, nodep = nodem, mp = mm;
  double sinip = std::sin(inclm), cosip = std::cos(inclm);
  double aycof_t = aycof, xlcof_t = xlcof, con41_t = con41, x1mth2_t = x1mth2, x7thm1_t = x7thm1;
  if (deep_space) {
    add_periodics(t, ep, xincp, nodep, argpp, mp);
    if (xincp < 0.0) {
      xincp = -xincp;
      nodep += kPi;
      argpp -= kPi;
    }
    if (ep < 0.0 || ep > 1.0) {
      out.error_code = static_cast<int>(Sgp4ErrorCode::kPerturbedEccentricity);
      return out;
    }
    sinip = std::sin(xincp);
    cosip = std::cos(xincp);
    aycof_t = -0.5 * kJ3OverJ2 * sinip;
    const double one_plus_cosip = std::fabs(cosip + 1.0) > 1.5e-12 ? 1.0 + cosip : 1.5e-12;
    xlcof_t = -0.25 * kJ3OverJ2 * sinip * (3.0 + 5.0 * cosip) / one_plus_cosip;
    const double cosisq = cosip * cosip;
    con41_t = 3.0 * cosisq - 1.0;
    x1mth2_t = 1.0 - cosisq;
    x7thm1_t = 7.0 * cosisq - 1.0;
  }

  // Long-period periodics.
  const double axnl = ep * std::cos(argpp);
  double temp = 1.0 / (am * (1.0 - ep * ep));
  const double aynl = ep * std::sin(argpp) + temp * aycof_t;
  const double xl = mp + argpp + nodep + temp * xlcof_t * axnl;

  // Kepler's equation in the equinoctial form, Newton steps limited to 0.95 rad.
  const double u = std::fmod(xl - nodep, kTwoPi);
  double eo1 = u;
  double sineo1 = 0.0, coseo1 = 0.0;
  double tem5 = 9999.9;
  for (int k = 1; std::fabs(tem5) >= 1.0e-12 && k <= 10; ++k) {
    sineo1 = std::sin(eo1);
    coseo1 = std::cos(eo1);
    tem5 = (u - aynl * coseo1 + axnl * sineo1 - eo1) / (1.0 - coseo1 * axnl - sineo1 * aynl);
    if (std::fabs(tem5) >= 0.95) tem5 = tem5 > 0.0 ? 0.95 : -0.95;
    eo1 += tem5;
  }

  // Short-period periodics.
  const double ecose = axnl * coseo1 + aynl * sineo1;
  const double esine = axnl * sineo1 - aynl * coseo1;
  const double el2 = axnl * axnl + aynl * aynl;
  const double pl = am * (1.0 - el2);
  if (pl < 0.0) {
    out.error_code = static_cast<int>(Sgp4ErrorCode::kSemiLatusRectum);
    return out;
  }
  const double rl = am * (1.0 - ecose);
  const double rdotl = std::sqrt(am) * esine / rl;
  const double rvdotl = std::sqrt(pl) / rl;
  const double betal = std::sqrt(1.0 - el2);
  temp = esine / (1.0 + betal);
  const double sinu = am / rl * (sineo1 - aynl - axnl * temp);
  const double cosu = am / rl * (coseo1 - axnl + aynl * temp);
  double su = std::atan2(sinu, cosu);
  const double sin2u = (cosu + cosu) * sinu;
  const double cos2u = 1.0 - 2.0 * sinu * sinu;
  temp = 1.0 / pl;
  const double temp1 = 0.5 * kJ2 * temp;
  const double temp2 = temp1 * temp;
  const double mrt = rl * (1.0 - 1.5 * temp2 * betal * con41_t) + 0.5 * temp1 * x1mth2_t * cos2u;
  su -= 0.25 * temp2 * x7thm1_t * sin2u;
  const double xnode = nodep + 1.5 * temp2 * cosip * sin2u;
  const double xinc = xincp + 1.5 * temp2 * cosip * sinip * cos2u;
  const double mvt = rdotl - nm * temp1 * x1mth2_t * sin2u / kXke;
  const double rvdot = rvdotl + nm * temp1 * (x1mth2_t * cos2u + 1.5 * con41_t) / kXke;

  // Orientation: unit vectors along the radius and the in-plane normal to it.
  const double sinsu = std::sin(su), cossu = std::cos(su);
  const double snod = std::sin(xnode), cnod = std::cos(xnode);
  const double sini = std::sin(xinc), cosi = std::cos(xinc);
  const double xmx = -snod * cosi;
  const double xmy = cnod * cosi;
  const Vec3 radial(xmx * sinsu + cnod * cossu, xmy * sinsu + snod * cossu, sini * sinsu);
  const Vec3 transverse(xmx * cossu - cnod * sinsu, xmy * cossu - snod * sinsu, sini * cossu);
  out.teme.position_m = radial * (mrt * kEarthRadiusKm * 1000.0);
  out.teme.velocity_mps = (radial * mvt + transverse * rvdot) * (kKmpsPerCanonicalVelocity * 1000.0);
  if (mrt < 1.0) out.error_code = static_cast<int>(Sgp4ErrorCode::kDecayed);
  return out;
}

Sgp4::Sgp4(const TwoLineElementSet& tle, Sgp4Mode mode) : model_(std::make_shared<const Model>(tle, mode)) {}

Sgp4State Sgp4::evaluate_minutes(double minutes) const noexcept { return model_->evaluate(minutes); }

CartesianState Sgp4::state_at_minutes(double minutes) const {
  const Sgp4State state = model_->evaluate(minutes);
  if (!state.ok()) throw error(state.error_code, minutes);
  return state.teme;
}

CartesianState Sgp4::state_at_mjd2000(double mjd2000_days) const {
  return state_at_minutes((mjd2000_days - model_->tle.epoch_mjd2000) * kMinutesPerDay);
}

const TwoLineElementSet& Sgp4::elements() const { return model_->tle; }

bool Sgp4::deep_space() const { return model_->deep_space; }

std::string sgp4_error_meaning(int code) {
  switch (code) {
    case 1:
      return "the mean eccentricity left [-0.001, 1) (drag has taken the orbit apart)";
    case 2:
      return "the mean motion is not positive";
    case 3:
      return "the eccentricity after the lunar-solar periodics left [0, 1]";
    case 4:
      return "the semi-latus rectum is negative";
    case 6:
      return "the satellite has decayed (its radius is below the Earth's)";
    case 7:
      return "the time is not finite or more than 1e8 minutes (190 years) from the epoch";
    default:
      return "unknown SGP4 error";
  }
}

Sgp4Error Sgp4::error(int code, double minutes) const {
  std::ostringstream what;
  what.precision(10);
  what << "SGP4: object " << model_->tle.catalog_number;
  if (!model_->tle.name.empty()) what << " (" << model_->tle.name << ")";
  what << " at " << minutes << " min from its epoch ("
       << format_mjd2000_as_utc(model_->tle.epoch_mjd2000 + minutes / kMinutesPerDay)
       << " UTC): " << sgp4_error_meaning(code) << ", code " << code;
  return Sgp4Error(static_cast<Sgp4ErrorCode>(code), model_->tle.catalog_number, minutes, what.str());
}

}  // namespace cambench
