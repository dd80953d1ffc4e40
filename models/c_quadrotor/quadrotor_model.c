/* Example hilsim C model: a quadrotor in PX4 quad-X motor order, written as
 * plain C11 with its own hand-written equations, in the shape of code that
 * Simulink Embedded Coder emits for a reusable-function model (an instance
 * struct holding parameters and states; initialize / step / terminate).
 *
 * Model (defaults are the x500 in src/sim presets, without rotor drag):
 *   motors   PX4 order: 1 front-right CCW, 2 rear-left CCW, 3 front-left CW,
 *            4 rear-right CW, at (+-arm_x, +-arm_y) in body FRD
 *   command  w_cmd = w_min + (w_max - w_min) u when armed, 0 when disarmed
 *   lag      first order, tau_up when speeding up, tau_down when slowing;
 *            exact exponential, evaluated at each integrator stage time
 *   thrust   F = kF w^2 (rho / 1.225) along body -z; yaw torque +kM F for a
 *            CCW rotor, -kM F for CW (positive = clockwise seen from above)
 *   drag     -c_lin (v - wind) in body axes, scaled by rho / 1.225
 *   body     6-DOF with a diagonal inertia and the gyroscopic term; RK4
 *   ground   a floor at ground_z: the body origin is kept ground_clearance
 *            above it, downward and horizontal motion and rotation stop
 *            while the thrust does not lift the vehicle (a simple landed state)
 * Sample time 1 ms. Units SI, NED / FRD, quaternion (w, x, y, z).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sim/model_plugin.h"

#define QUAD_ROTORS 4
#define QUAD_SAMPLE_TIME_S 0.001
#define QUAD_CLEARANCE_M 0.2
#define QUAD_RHO_REF 1.225
/* the tests build a copy that reports a wrong ABI version */
#ifndef QUAD_REPORTED_ABI_VERSION
#define QUAD_REPORTED_ABI_VERSION HILSIM_MODEL_ABI_VERSION
#endif

/* tunable parameters (Simulink: model_P) */
typedef struct QuadParams {
  double mass_kg;
  double ixx_kg_m2, iyy_kg_m2, izz_kg_m2;
  double arm_x_m, arm_y_m;
  double thrust_coefficient_n_s2;
  double moment_coefficient_m;
  double omega_min_rad_s, omega_max_rad_s;
  double time_constant_up_s, time_constant_down_s;
  double linear_drag_n_s_m;
} QuadParams;

/* rigid-body state: p[3] v[3] q[4] w[3] */
typedef struct QuadBody {
  double p[3], v[3], q[4], w[3];
} QuadBody;

struct HilsimModelInstance {
  QuadParams prm;
  QuadBody x;
  double omega[QUAD_ROTORS];
  int on_ground;
};

static const HilsimModelInfo kInfo = {QUAD_REPORTED_ABI_VERSION,
                                      (uint32_t)sizeof(HilsimModelInputs),
                                      (uint32_t)sizeof(HilsimModelOutputs),
                                      QUAD_ROTORS,
                                      QUAD_SAMPLE_TIME_S,
                                      QUAD_CLEARANCE_M,
                                      "c_quadrotor"};

static const double kPosX[QUAD_ROTORS] = {1.0, -1.0, 1.0, -1.0};
static const double kPosY[QUAD_ROTORS] = {1.0, -1.0, -1.0, 1.0};
static const double kSpin[QUAD_ROTORS] = {1.0, 1.0, -1.0, -1.0};

static void default_params(QuadParams* p) {
  p->mass_kg = 2.064;
  p->ixx_kg_m2 = 0.02167;
  p->iyy_kg_m2 = 0.02167;
  p->izz_kg_m2 = 0.04;
  p->arm_x_m = 0.174;
  p->arm_y_m = 0.174;
  p->thrust_coefficient_n_s2 = 8.54858e-6;
  p->moment_coefficient_m = 0.016;
  p->omega_min_rad_s = 150.0;
  p->omega_max_rad_s = 1000.0;
  p->time_constant_up_s = 0.0125;
  p->time_constant_down_s = 0.025;
  p->linear_drag_n_s_m = 0.0;
}

/* rotation matrix body -> NED from a unit quaternion, row-major */
static void rotation(const double q[4], double r[9]) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  r[0] = 1 - 2 * (y * y + z * z);
  r[1] = 2 * (x * y - w * z);
  r[2] = 2 * (x * z + w * y);
  r[3] = 2 * (x * y + w * z);
  r[4] = 1 - 2 * (x * x + z * z);
  r[5] = 2 * (y * z - w * x);
  r[6] = 2 * (x * z - w * y);
  r[7] = 2 * (y * z + w * x);
  r[8] = 1 - 2 * (x * x + y * y);
}

/* derivative of the body state for given rotor speeds */
static void derivative(const HilsimModelInstance* m, const QuadBody* s, const double omega[QUAD_ROTORS],
                       const HilsimModelInputs* in, QuadBody* d) {
  const QuadParams* p = &m->prm;
  double q[4], r[9];
  double n = sqrt(s->q[0] * s->q[0] + s->q[1] * s->q[1] + s->q[2] * s->q[2] + s->q[3] * s->q[3]);
  int i;
  for (i = 0; i < 4; ++i) q[i] = s->q[i] / n;
  rotation(q, r);
  const double sigma = in->air_density_kg_m3 / QUAD_RHO_REF;

  /* rotor thrust and torques */
  double thrust = 0, tx = 0, ty = 0, tz = 0;
  for (i = 0; i < QUAD_ROTORS; ++i) {
    const double f = p->thrust_coefficient_n_s2 * sigma * omega[i] * omega[i];
    thrust += f;
    tx += -kPosY[i] * p->arm_y_m * f;
    ty += kPosX[i] * p->arm_x_m * f;
    tz += kSpin[i] * p->moment_coefficient_m * f;
  }

  /* air-relative velocity in body axes: R^T (v - wind) */
  const double va[3] = {s->v[0] - in->wind_ned_m_s[0], s->v[1] - in->wind_ned_m_s[1], s->v[2] - in->wind_ned_m_s[2]};
  double fb[3];
  for (i = 0; i < 3; ++i) {
    const double vb = r[0 + i] * va[0] + r[3 + i] * va[1] + r[6 + i] * va[2];
    fb[i] = -p->linear_drag_n_s_m * sigma * vb;
  }
  fb[2] -= thrust;

  /* translational: a = g + (R fb + F_ext) / m */
  for (i = 0; i < 3; ++i) {
    d->p[i] = s->v[i];
    d->v[i] =
        in->gravity_ned_m_s2[i] +
        (r[3 * i] * fb[0] + r[3 * i + 1] * fb[1] + r[3 * i + 2] * fb[2] + in->external_force_ned_n[i]) / p->mass_kg;
  }

  /* attitude: q' = q (x) (0, w) / 2, using the unnormalised q */
  const double* w = s->w;
  d->q[0] = 0.5 * (-s->q[1] * w[0] - s->q[2] * w[1] - s->q[3] * w[2]);
  d->q[1] = 0.5 * (s->q[0] * w[0] + s->q[2] * w[2] - s->q[3] * w[1]);
  d->q[2] = 0.5 * (s->q[0] * w[1] - s->q[1] * w[2] + s->q[3] * w[0]);
  d->q[3] = 0.5 * (s->q[0] * w[2] + s->q[1] * w[1] - s->q[2] * w[0]);

  /* Euler's equations, diagonal inertia */
  const double ix = p->ixx_kg_m2, iy = p->iyy_kg_m2, iz = p->izz_kg_m2;
  tx += in->external_torque_body_n_m[0];
  ty += in->external_torque_body_n_m[1];
  tz += in->external_torque_body_n_m[2];
  d->w[0] = (tx - (iz - iy) * w[1] * w[2]) / ix;
  d->w[1] = (ty - (ix - iz) * w[2] * w[0]) / iy;
  d->w[2] = (tz - (iy - ix) * w[0] * w[1]) / iz;
}

static void add_scaled(const QuadBody* a, const QuadBody* d, double h, QuadBody* out) {
  int i;
  for (i = 0; i < 3; ++i) {
    out->p[i] = a->p[i] + h * d->p[i];
    out->v[i] = a->v[i] + h * d->v[i];
    out->w[i] = a->w[i] + h * d->w[i];
  }
  for (i = 0; i < 4; ++i) out->q[i] = a->q[i] + h * d->q[i];
}

HILSIM_MODEL_EXPORT const HilsimModelInfo* hilsim_model_info(void) { return &kInfo; }

HILSIM_MODEL_EXPORT HilsimModelInstance* hilsim_model_create(void) {
  HilsimModelInstance* m = (HilsimModelInstance*)calloc(1, sizeof(HilsimModelInstance));
  if (m == NULL) return NULL;
  default_params(&m->prm);
  m->x.q[0] = 1.0;
  return m;
}

HILSIM_MODEL_EXPORT int hilsim_model_set_parameter(HilsimModelInstance* m, const char* name, double value) {
  if (m == NULL || name == NULL || !isfinite(value)) return 1;
  struct {
    const char* key;
    double* field;
    int positive;
  } table[] = {
      {"mass_kg", &m->prm.mass_kg, 1},
      {"ixx_kg_m2", &m->prm.ixx_kg_m2, 1},
      {"iyy_kg_m2", &m->prm.iyy_kg_m2, 1},
      {"izz_kg_m2", &m->prm.izz_kg_m2, 1},
      {"arm_x_m", &m->prm.arm_x_m, 1},
      {"arm_y_m", &m->prm.arm_y_m, 1},
      {"thrust_coefficient_n_s2", &m->prm.thrust_coefficient_n_s2, 1},
      {"moment_coefficient_m", &m->prm.moment_coefficient_m, 0},
      {"omega_min_rad_s", &m->prm.omega_min_rad_s, 0},
      {"omega_max_rad_s", &m->prm.omega_max_rad_s, 1},
      {"time_constant_up_s", &m->prm.time_constant_up_s, 1},
      {"time_constant_down_s", &m->prm.time_constant_down_s, 1},
      {"linear_drag_n_s_m", &m->prm.linear_drag_n_s_m, 0},
  };
  size_t i;
  for (i = 0; i < sizeof(table) / sizeof(table[0]); ++i) {
    if (strcmp(table[i].key, name) == 0) {
      if (table[i].positive ? !(value > 0.0) : !(value >= 0.0)) return 2;
      *table[i].field = value;
      return 0;
    }
  }
  return 1;
}

HILSIM_MODEL_EXPORT int hilsim_model_initialize(HilsimModelInstance* m, const HilsimModelState* s) {
  int i;
  if (m == NULL || s == NULL) return 1;
  if (m->prm.omega_max_rad_s <= m->prm.omega_min_rad_s) return 2;
  for (i = 0; i < 3; ++i) {
    m->x.p[i] = s->position_ned_m[i];
    m->x.v[i] = s->velocity_ned_m_s[i];
    m->x.w[i] = s->omega_body_rad_s[i];
  }
  double n = 0;
  for (i = 0; i < 4; ++i) n += s->q_ned_body[i] * s->q_ned_body[i];
  if (!(n > 0.0)) return 3;
  n = sqrt(n);
  for (i = 0; i < 4; ++i) m->x.q[i] = s->q_ned_body[i] / n;
  for (i = 0; i < QUAD_ROTORS; ++i) m->omega[i] = 0.0;
  m->on_ground = 0;
  return 0;
}

HILSIM_MODEL_EXPORT int hilsim_model_step(HilsimModelInstance* m, const HilsimModelInputs* in,
                                          HilsimModelOutputs* out) {
  if (m == NULL || in == NULL || out == NULL) return 1;
  const QuadParams* p = &m->prm;
  const double h = QUAD_SAMPLE_TIME_S;
  double w_mid[QUAD_ROTORS], w_end[QUAD_ROTORS];
  int i;

  /* motor speeds at the start, middle and end of the step (exact lag) */
  for (i = 0; i < QUAD_ROTORS; ++i) {
    double u = in->actuator_controls[i];
    if (!isfinite(u) || u < 0.0) u = 0.0;
    if (u > 1.0) u = 1.0;
    const double cmd = in->armed ? p->omega_min_rad_s + (p->omega_max_rad_s - p->omega_min_rad_s) * u : 0.0;
    const double tau = cmd > m->omega[i] ? p->time_constant_up_s : p->time_constant_down_s;
    const double e = exp(-0.5 * h / tau);
    w_mid[i] = cmd + (m->omega[i] - cmd) * e;
    w_end[i] = cmd + (m->omega[i] - cmd) * e * e;
  }

  /* RK4 over the rigid body */
  QuadBody k1, k2, k3, k4, tmp;
  derivative(m, &m->x, m->omega, in, &k1);
  add_scaled(&m->x, &k1, 0.5 * h, &tmp);
  derivative(m, &tmp, w_mid, in, &k2);
  add_scaled(&m->x, &k2, 0.5 * h, &tmp);
  derivative(m, &tmp, w_mid, in, &k3);
  add_scaled(&m->x, &k3, h, &tmp);
  derivative(m, &tmp, w_end, in, &k4);
  for (i = 0; i < 3; ++i) {
    m->x.p[i] += h / 6.0 * (k1.p[i] + 2 * k2.p[i] + 2 * k3.p[i] + k4.p[i]);
    m->x.v[i] += h / 6.0 * (k1.v[i] + 2 * k2.v[i] + 2 * k3.v[i] + k4.v[i]);
    m->x.w[i] += h / 6.0 * (k1.w[i] + 2 * k2.w[i] + 2 * k3.w[i] + k4.w[i]);
  }
  double n = 0;
  for (i = 0; i < 4; ++i) {
    m->x.q[i] += h / 6.0 * (k1.q[i] + 2 * k2.q[i] + 2 * k3.q[i] + k4.q[i]);
    n += m->x.q[i] * m->x.q[i];
  }
  n = sqrt(n);
  for (i = 0; i < 4; ++i) m->x.q[i] /= n;
  for (i = 0; i < QUAD_ROTORS; ++i) m->omega[i] = w_end[i];

  /* accelerations at the end of the step */
  QuadBody d;
  derivative(m, &m->x, m->omega, in, &d);

  /* the floor: hold the vehicle on it while the net force pushes down */
  const double floor_z = in->ground_z_ned_m - QUAD_CLEARANCE_M;
  m->on_ground = 0;
  if (m->x.p[2] >= floor_z) {
    m->on_ground = 1;
    m->x.p[2] = floor_z;
    if (m->x.v[2] > 0.0) m->x.v[2] = 0.0;
    if (d.v[2] >= 0.0) {
      for (i = 0; i < 3; ++i) {
        m->x.v[i] = 0.0;
        m->x.w[i] = 0.0;
        d.v[i] = 0.0;
        d.w[i] = 0.0;
      }
    }
  }

  for (i = 0; i < 3; ++i) {
    out->position_ned_m[i] = m->x.p[i];
    out->velocity_ned_m_s[i] = m->x.v[i];
    out->omega_body_rad_s[i] = m->x.w[i];
    out->accel_ned_m_s2[i] = d.v[i];
    out->angular_accel_body_rad_s2[i] = d.w[i];
  }
  for (i = 0; i < 4; ++i) out->q_ned_body[i] = m->x.q[i];
  out->on_ground = m->on_ground;
  return 0;
}

HILSIM_MODEL_EXPORT void hilsim_model_terminate(HilsimModelInstance* m) { free(m); }
