/*
 * fathom plugin ABI, version 3 (plain C; no STL, no exceptions cross it).
 *
 * A plugin is a shared library exporting exactly one symbol:
 *
 *     const fathom_plugin_desc* fathom_plugin_entry(void);
 *
 * returning a descriptor that lives as long as the library is loaded. The host
 * refuses the library (naming the file) if `abi_version` differs from
 * FATHOM_ABI_VERSION or `struct_size` from sizeof(fathom_plugin_desc): a stale
 * .so fails at load time, never with silently wrong numbers.
 *
 * Data moves through a per-vehicle bus of named double arrays ("signals", see
 * <fathom/signals.h>); the host hands out stable pointers at configure time,
 * so a step costs no lookups. Everything is marine convention: world NED,
 * body FRD at the body origin, SI units, radians.
 *
 * The host owns all running state (docs/architecture.md, "Model and state"):
 * an instance's state is everything its step changes (integrators, filters,
 * delay lines, random streams, accumulated metrics). Version 2 makes every
 * plugin say how big that state is, write it out, read it back and reset it,
 * so the host can reset a run to a new seed, clone it, or save and restore it
 * mid-run, with logs identical to a fresh run's. What configure derives from
 * the parameters (gains, schedules, tables) is not state: a clone is configured
 * from the same parameters, then given the state.
 *
 * Changes from version 1: `reset` takes the new per-instance seed and returns
 * a status; `state_size`, `save_state` and `load_state` are new; all of reset,
 * state_size, save_state and load_state are required (a plugin without running
 * state returns 0 from state_size). A version-1 plugin is refused at load time
 * with a message saying this.
 *
 * Changes from version 2: `evaluate`, the stage evaluation of actuator and
 * environment plugins (optional; NULL keeps the plugin's contribution held
 * over the step).
 * The host's 4th-order integrator (<physics integrator="rk4">) evaluates the
 * environment at the intermediate states of each step through it. The
 * descriptor grew, so a version-2 plugin is refused at load time: rebuilding
 * it against these headers is enough (a C++ plugin needs no source change).
 *
 * Most authors never see this header: <fathom/plugin.hpp> wraps it in C++.
 */
#ifndef FATHOM_PLUGIN_H_
#define FATHOM_PLUGIN_H_

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define FATHOM_ABI_VERSION 3u

#if defined(_WIN32)
#define FATHOM_EXPORT __declspec(dllexport)
#else
#define FATHOM_EXPORT __attribute__((visibility("default")))
#endif

/* The kind fixes the step phase a plugin runs in (docs/architecture.md, "The step"). */
typedef enum fathom_kind {
  FATHOM_KIND_SENSOR = 1,      /* phase 1: true state -> measured state          */
  FATHOM_KIND_GUIDANCE = 2,    /* phase 2: mission -> references                 */
  FATHOM_KIND_CONTROLLER = 3,  /* phase 3: references + measurement -> wrench    */
  FATHOM_KIND_ALLOCATOR = 4,   /* phase 4: wrench -> thruster commands           */
  FATHOM_KIND_ACTUATOR = 5,    /* phase 5: thruster commands -> body wrench      */
  FATHOM_KIND_ENVIRONMENT = 6  /* phase 6: hydrodynamics, restoring, current ... */
} fathom_kind;

/* One parameter as written in the world file, flattened: an attribute of
 * <plugin> is key "name"; <gain kp="1"/> inside it is key "gain.kp"; the text of
 * <Q>1 2 3</Q> is key "Q"; deeper nesting joins with '.'. `index` is the
 * occurrence of the top-level child element among its same-named siblings
 * (0 for the first <sine>, 1 for the second ...), so repeated groups can be told
 * apart; `line` is the world-file line, for error messages. */
typedef struct fathom_param {
  const char* key;
  const char* value;
  int32_t line;
  int32_t index;
} fathom_param;

/* A parameter a plugin accepts, as `fathom plugins` lists it. `type` is one of
 * "double", "int", "bool", "string", "vector" (whitespace-separated doubles;
 * `size` > 0 fixes the count, 0 means any count). default_value NULL means
 * required. The host validates names and types before configure is called. */
typedef struct fathom_param_info {
  const char* name;
  const char* type;
  int32_t size;
  const char* default_value;
  const char* unit;
  const char* help;
} fathom_param_info;

/* Static facts about the vehicle, marine convention (body FRD at the origin). */
typedef struct fathom_vehicle_info {
  const char* name;
  const char* model_path;  /* absolute path of the URDF */
  double mass;             /* kg, all links */
  double cog[3];           /* centre of gravity in body FRD, m */
  double inertia_cog[9];   /* inertia about the CoG, body FRD axes, row-major, kg m^2 */
  double mrb[36];          /* rigid-body mass matrix M_RB about the origin, row-major */
} fathom_vehicle_info;

typedef struct fathom_world_info {
  const char* name;
  const char* world_path;  /* absolute path of the world file */
  double step;             /* physics step, s */
  double duration;         /* s */
  double gravity;          /* m/s^2, along NED +z */
  double water_density;    /* kg/m^3 */
  uint64_t seed;           /* world seed */
  int32_t num_vehicles;
  const char* const* vehicle_names;  /* world plugins reach vehicle v's bus as "v/signal" */
} fathom_world_info;

/* A rigid sub-frame of the vehicle (a URDF link), pose in body FRD. For links
 * below a non-fixed joint, the pose at joint position zero and the joint axis
 * (body FRD, unit) are given; axis is zero for fixed links. */
typedef struct fathom_link_info {
  double xyz[3];
  double R[9];   /* rotation link -> body FRD, row-major */
  double axis[3];
} fathom_link_info;

/* A collision shape of the vehicle (URDF <collision>), pose in body FRD. */
typedef enum fathom_shape_type {
  FATHOM_SHAPE_BOX = 1,       /* size = full extents x y z of its frame */
  FATHOM_SHAPE_CYLINDER = 2,  /* size = radius, length (along its frame's z), 0 */
  FATHOM_SHAPE_SPHERE = 3,    /* size = radius, 0, 0 */
  FATHOM_SHAPE_MESH = 4       /* vertices (xyz triples, shape frame, scaled), triangles */
} fathom_shape_type;

typedef struct fathom_shape_info {
  int32_t type;
  double size[3];
  double xyz[3];  /* shape frame origin in body FRD, m */
  double R[9];    /* rotation shape frame -> body FRD, row-major */
  int32_t num_vertices;
  const double* vertices;
  /* Meshes: the triangles as vertex indices, three per triangle, in the
   * mesh file's winding; num_indices = 3 x triangles (0 if the file has none). */
  int32_t num_indices;
  const uint32_t* indices;
} fathom_shape_info;

/* What the host offers a plugin instance. Valid from create to destroy. */
typedef struct fathom_host {
  uint32_t struct_size;
  void* ctx;
  const fathom_world_info* world;
  const fathom_vehicle_info* vehicle;  /* NULL for world-level plugins */
  uint64_t seed;                       /* per-instance seed derived from the world seed */
  /* DOFs this instance owns (controllers): owned[i] != 0 for X Y Z K M N. */
  int32_t owned[6];

  /* Get or create a bus signal of `size` doubles (zero-initialised). The pointer
   * stays valid for the instance's lifetime. Returns NULL and records an error
   * if the signal exists with another size. */
  double* (*signal)(void* ctx, const char* name, int32_t size);
  /* Size of an existing signal, or -1. */
  int32_t (*signal_size)(void* ctx, const char* name);
  /* Add a log column whose value is read from *value at each log row. */
  int32_t (*log_column)(void* ctx, const char* name, const double* value);
  /* Report a scalar metric into summary.json (call from finish). */
  void (*metric)(void* ctx, const char* name, double value);
  /* Record an error; `key` may be NULL, `line` 0 (then the host uses the line
   * of the <plugin> element). The host adds the world file and plugin name. */
  void (*error)(void* ctx, const char* key, int32_t line, const char* message);
  /* Warnings go to stderr with the plugin's name. */
  void (*warn)(void* ctx, const char* message);
  /* Link pose by URDF link name; returns 0 when unknown. */
  int32_t (*link)(void* ctx, const char* link_name, fathom_link_info* out);
  /* Link name of a URDF joint's child; NULL when unknown. */
  const char* (*joint_child)(void* ctx, const char* joint_name);
  /* The URDF's <gazebo> blocks, raw XML, index 0..n-1; NULL past the end. */
  const char* (*model_block)(void* ctx, int32_t index);
  /* Collision shape `index` (0..n-1) of the vehicle; returns 0 past the end. */
  int32_t (*collision)(void* ctx, int32_t index, fathom_shape_info* out);
  /* This instance's update period (s): 1/rate, or the physics step when the
   * world gives no rate. Known at configure time. */
  double period;
} fathom_host;

typedef struct fathom_step_info {
  double t;      /* simulated time at the start of this step, s */
  double dt;     /* time since this plugin's previous step (1/rate), s */
  uint64_t step; /* physics step counter */
  /* Controllers: this instance's private 6-wrench output (X Y Z K M N, body FRD,
   * at the origin). It holds its value between updates (zero-order hold); the
   * host copies the owned components into the bus signal "tau". NULL otherwise. */
  double* wrench_out;
} fathom_step_info;

/* One intermediate stage of a physics step (plugin ABI v3, `evaluate`). */
typedef struct fathom_stage_info {
  double t;       /* time of this stage, s: the step's start t0 plus a fraction of dt */
  double t0;      /* start of the step, s (what step's info->t was) */
  double dt;      /* the physics step, s */
  uint64_t step;  /* physics step counter of the step this stage belongs to */
  int32_t stage;  /* 2, 3, 4 for RK4 (stage 1 is the step's own call to step) */
} fathom_stage_info;

typedef struct fathom_plugin_desc {
  uint32_t abi_version; /* FATHOM_ABI_VERSION */
  uint32_t struct_size; /* sizeof(fathom_plugin_desc) */
  const char* name;
  const char* version;
  int32_t kind;         /* fathom_kind */
  const char* summary;  /* one line */
  /* Controllers: DOFs owned when the world file gives no dofs= (e.g. "z" or
   * "u v yaw" or "all"); NULL or "" for other kinds. */
  const char* default_dofs;
  const fathom_param_info* params;
  int32_t num_params;
  /* Return an instance or NULL (after host->error). */
  void* (*create)(const fathom_host* host);
  /* Return 0 on success; nonzero after host->error. */
  int32_t (*configure)(void* self, const fathom_param* params, int32_t num_params);
  /* Required. Back to the state right after configure, as if the instance
   * had been created with per-instance seed `seed` (host->seed already holds
   * it when this is called). Whatever configure wrote to the bus is written
   * again here if it depends on the seed; the host restores the rest of the
   * bus itself. Return 0; nonzero after host->error. */
  int32_t (*reset)(void* self, uint64_t seed);
  /* Return 0 on success; nonzero after host->error stops the run. */
  int32_t (*step)(void* self, const fathom_step_info* info);
  /* Optional, actuator and environment plugins only (NULL otherwise, or when
   * the output may be held over a physics step). The stage evaluation of the
   * 4th-order integrator: the host has written an intermediate state of the
   * step into the bus signal "state" (and the world's other vehicles' states)
   * and the other plugins' held outputs into "wrench"; evaluate adds this
   * plugin's force at that state and at time info->t to "wrench", exactly as
   * step would, and an environment plugin may write "current" and
   * "added_mass" as step does. Actuators are evaluated first, from the
   * wrench before the actuate phase (tau for a vehicle without actuators, else
   * zero), with the commands of the step held; then the environment. It has no
   * side effects: it changes no running state (no random draws, no filters,
   * no log values) and writes no other signal, so a step with stages leaves
   * the plugin exactly as step alone would. The host restores "state",
   * "wrench", "current" and "added_mass" after the stages. Called only when
   * the plugin runs every physics step (no rate=). Return 0; nonzero after
   * host->error stops the run. */
  int32_t (*evaluate)(const void* self, const fathom_stage_info* info);
  /* End of run: report metrics. May be NULL. */
  void (*finish)(void* self);
  /* Required. Bytes of the instance's running state now (0 if it has none). */
  uint64_t (*state_size)(const void* self);
  /* Required. Write exactly `size` (= state_size) bytes of running state to
   * `out`. Return 0; nonzero after host->error. */
  int32_t (*save_state)(const void* self, void* out, uint64_t size);
  /* Required. Read `size` bytes written by save_state of an instance of the
   * same plugin configured with the same parameters (the host checks that).
   * Return 0; nonzero after host->error if the bytes do not fit. */
  int32_t (*load_state)(void* self, const void* in, uint64_t size);
  void (*destroy)(void* self);
} fathom_plugin_desc;

typedef const fathom_plugin_desc* (*fathom_plugin_entry_fn)(void);
#define FATHOM_PLUGIN_ENTRY_SYMBOL "fathom_plugin_entry"

#ifdef __cplusplus
}
#endif

#endif /* FATHOM_PLUGIN_H_ */
