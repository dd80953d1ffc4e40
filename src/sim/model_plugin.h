/* hilsim model plug-in ABI: a vehicle model compiled from C and loaded from a
 * shared library, in the shape Simulink Embedded Coder gives a model built as
 * a "reusable function" (an instance pointer, initialize / step / terminate
 * over input and output structs, one fixed sample time).
 *
 * A plug-in library exports these C symbols:
 *
 *   const HilsimModelInfo* hilsim_model_info(void);
 *       Static description; the host checks abi_version first.
 *   HilsimModelInstance* hilsim_model_create(void);
 *       New independent instance (many per process), or NULL on failure.
 *   int hilsim_model_initialize(HilsimModelInstance*, const HilsimModelState* initial);
 *       Put the vehicle at `initial` with actuators at rest; 0 on success.
 *       May be called again on the same instance to restart it.
 *   int hilsim_model_step(HilsimModelInstance*, const HilsimModelInputs*, HilsimModelOutputs*);
 *       Advance by exactly info->sample_time_s with the inputs held; write the
 *       outputs at the end of the step; 0 on success. The host calls it
 *       dt / sample_time_s times per host step and rejects a host dt that is
 *       not a whole multiple of the sample time.
 *   void hilsim_model_terminate(HilsimModelInstance*);
 *       Release the instance; NULL is ignored.
 * Optional:
 *   int hilsim_model_set_parameter(HilsimModelInstance*, const char* name, double value);
 *       Tune a named parameter before initialize (Simulink tunable parameter);
 *       0 on success, nonzero for an unknown name or a bad value.
 *
 * Frames and units: NED world, FRD body, SI units, quaternions (w, x, y, z)
 * rotating body vectors into NED; as in src/sim/vehicle_state.h.
 * Threading: the host steps an instance from one thread at a time; different
 * instances may run on different threads, so a model keeps no mutable
 * global state.
 * ABI rules: all fields are fixed-size; a change of layout bumps
 * HILSIM_MODEL_ABI_VERSION; struct_size fields let the host detect a mismatch.
 */
#ifndef HILSIM_SIM_MODEL_PLUGIN_H
#define HILSIM_SIM_MODEL_PLUGIN_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define HILSIM_MODEL_ABI_VERSION 1u
#define HILSIM_MODEL_MAX_ACTUATORS 16

#if defined(__GNUC__)
#define HILSIM_MODEL_EXPORT __attribute__((visibility("default")))
#else
#define HILSIM_MODEL_EXPORT
#endif

typedef struct HilsimModelInstance HilsimModelInstance; /* opaque, owned by the library */

typedef struct HilsimModelInfo {
  uint32_t abi_version; /* HILSIM_MODEL_ABI_VERSION the library was built against */
  uint32_t inputs_size; /* sizeof(HilsimModelInputs) in the library */
  uint32_t outputs_size; /* sizeof(HilsimModelOutputs) in the library */
  int32_t actuator_count; /* channels read from actuator_controls[0..] (1..16) */
  double sample_time_s; /* fixed step, > 0 */
  double ground_clearance_m; /* body origin above the lowest contact point, level */
  const char* name; /* short model name, static storage */
} HilsimModelInfo;

/* initial state for initialize */
typedef struct HilsimModelState {
  double position_ned_m[3];
  double velocity_ned_m_s[3];
  double q_ned_body[4]; /* w, x, y, z */
  double omega_body_rad_s[3];
} HilsimModelState;

/* held constant over one step */
typedef struct HilsimModelInputs {
  double actuator_controls[HILSIM_MODEL_MAX_ACTUATORS]; /* motors [0, 1], others [-1, 1] */
  int32_t armed; /* nonzero when armed */
  int32_t reserved0;
  double wind_ned_m_s[3];
  double air_density_kg_m3;
  double gravity_ned_m_s2[3];
  double ground_z_ned_m; /* ground height under the vehicle */
  double external_force_ned_n[3];
  double external_torque_body_n_m[3];
  double dt_s; /* = sample_time_s */
} HilsimModelInputs;

/* state at the end of the step */
typedef struct HilsimModelOutputs {
  double position_ned_m[3];
  double velocity_ned_m_s[3];
  double q_ned_body[4]; /* w, x, y, z */
  double omega_body_rad_s[3];
  double accel_ned_m_s2[3]; /* dv/dt, gravity's effect included */
  double angular_accel_body_rad_s2[3];
  int32_t on_ground; /* nonzero when touching the ground */
  int32_t reserved0;
} HilsimModelOutputs;

typedef const HilsimModelInfo* (*HilsimModelInfoFn)(void);
typedef HilsimModelInstance* (*HilsimModelCreateFn)(void);
typedef int (*HilsimModelInitializeFn)(HilsimModelInstance*, const HilsimModelState*);
typedef int (*HilsimModelStepFn)(HilsimModelInstance*, const HilsimModelInputs*, HilsimModelOutputs*);
typedef void (*HilsimModelTerminateFn)(HilsimModelInstance*);
typedef int (*HilsimModelSetParameterFn)(HilsimModelInstance*, const char*, double);

HILSIM_MODEL_EXPORT const HilsimModelInfo* hilsim_model_info(void);
HILSIM_MODEL_EXPORT HilsimModelInstance* hilsim_model_create(void);
HILSIM_MODEL_EXPORT int hilsim_model_initialize(HilsimModelInstance* instance, const HilsimModelState* initial);
HILSIM_MODEL_EXPORT int hilsim_model_step(HilsimModelInstance* instance, const HilsimModelInputs* inputs,
                                          HilsimModelOutputs* outputs);
HILSIM_MODEL_EXPORT void hilsim_model_terminate(HilsimModelInstance* instance);
HILSIM_MODEL_EXPORT int hilsim_model_set_parameter(HilsimModelInstance* instance, const char* name, double value);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* HILSIM_SIM_MODEL_PLUGIN_H */
