/* MuJoCo's cost per step for the job kinetostat does every step, on the same model.
 *
 *   mujoco_bench MODEL.urdf MODEL.spec [STEPS|auto [REPEATS [SECONDS]]]
 *
 * MODEL.urdf and MODEL.spec are written by benches/peers/prepare.py (the URDF without meshes,
 * with a <mujoco><compiler .../></mujoco> element that keeps the URDF's inertias as given; the
 * spec holds the time step, one motion law per joint, the loaded body and force, and a
 * reference computed from the URDF alone).
 *
 * First the model check: MuJoCo's total mass, and at one held-still pose every joint's effort
 * under gravity (qfrc_inverse), under gravity and the force (from cfrc_int, below), and its
 * diagonal mass-matrix entry, each against the URDF's; the program exits 2 if one differs.
 *
 * Then two timings, each STEPS steps, REPEATS times (default 5), the median printed in
 * microseconds per step. STEPS "auto" (the default) takes as many steps as fill about SECONDS
 * (default 0.5 s) per repeat, measured on a first short run, between 2000 and 200000:
 *   inverse: per step, qpos, qvel, qacc set from the laws at t, xfrc_applied set on the loaded
 *            body, mj_inverse (joint efforts) and mj_rnePostConstraint (every body's 6-D
 *            interaction force with its parent, cfrc_int, and its external force, cfrc_ext),
 *            and every joint's effort with the external force as cdof . cfrc_int: the job of
 *            kinetostat's step with every reaction wrench. Setting the state is timed too.
 *   step:    bare mj_step (forward dynamics, Euler, the model's joints free under gravity and
 *            the force), the state reset to the laws' start every second (or period) of
 *            simulated time; for reference.
 * A checksum of the results is printed so the work cannot be optimised away.
 *
 * The last line is machine-readable:
 *   RESULT <name> inverse_us <median> step_us <median>
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <mujoco/mujoco.h>

#define MAXJ 256

typedef enum { LAW_SIN, LAW_COS2, LAW_CUBIC } law_kind;

typedef struct {
  char joint[128];
  law_kind kind;
  double p[4];
  int qadr, dadr;
} law;

typedef struct {
  char joint[128];
  double q, tau_g, tau_gf, mjj;
} hold;

typedef struct {
  double dt, period, total_mass, force[3];
  char load[128];
  law laws[MAXJ];
  int nlaws;
  hold holds[MAXJ];
  int nholds;
} spec;

static void die(const char* msg, const char* arg) {
  fprintf(stderr, "mujoco_bench: %s%s\n", msg, arg ? arg : "");
  exit(1);
}

static void read_spec(const char* path, spec* s) {
  FILE* f = fopen(path, "r");
  if (!f) die("cannot open ", path);
  memset(s, 0, sizeof(*s));
  char line[1024], kind[32];
  while (fgets(line, sizeof line, f)) {
    if (line[0] == '#' || line[0] == '\n') continue;
    if (sscanf(line, "dt %lf", &s->dt) == 1) continue;
    if (sscanf(line, "period %lf", &s->period) == 1) continue;
    if (sscanf(line, "total_mass %lf", &s->total_mass) == 1) continue;
    /* The load's point (the loaded body's centre of mass, where xfrc_applied acts anyway);
     * before "load", which sscanf would also match on this line. */
    if (strncmp(line, "load_com ", 9) == 0) continue;
    if (sscanf(line, "load %127s %lf %lf %lf", s->load, &s->force[0], &s->force[1],
               &s->force[2]) == 4)
      continue;
    if (strncmp(line, "law ", 4) == 0) {
      if (s->nlaws == MAXJ) die("too many laws in ", path);
      law* l = &s->laws[s->nlaws++];
      int n = sscanf(line, "law %127s %31s %lf %lf %lf %lf", l->joint, kind, &l->p[0],
                     &l->p[1], &l->p[2], &l->p[3]);
      if (!strcmp(kind, "sin") && n == 6) l->kind = LAW_SIN;
      else if (!strcmp(kind, "cos2") && n == 4) l->kind = LAW_COS2;
      else if (!strcmp(kind, "cubic") && n == 4) l->kind = LAW_CUBIC;
      else die("bad law line: ", line);
      continue;
    }
    if (strncmp(line, "hold ", 5) == 0) {
      if (s->nholds == MAXJ) die("too many holds in ", path);
      hold* h = &s->holds[s->nholds++];
      if (sscanf(line, "hold %127s %lf %lf %lf %lf", h->joint, &h->q, &h->tau_g, &h->tau_gf,
                 &h->mjj) != 5)
        die("bad hold line: ", line);
      continue;
    }
    die("unknown line: ", line);
  }
  fclose(f);
  if (s->dt <= 0 || s->period <= 0 || !s->load[0] || !s->nlaws) die("incomplete spec ", path);
}

/* Position, velocity and acceleration of a law at t. */
static inline void law_eval(const law* l, double t, double* q, double* qd, double* qdd) {
  switch (l->kind) {
    case LAW_SIN: { /* off + a sin(w t + ph) */
      double a = l->p[1], w = l->p[2], x = w * t + l->p[3];
      double s = sin(x), c = cos(x);
      *q = l->p[0] + a * s;
      *qd = a * w * c;
      *qdd = -a * w * w * s;
      break;
    }
    case LAW_COS2: { /* a cos^2(w t) = a (1 + cos 2wt) / 2 */
      double a = l->p[0], w = l->p[1], x = 2 * w * t;
      double s = sin(x), c = cos(x);
      *q = 0.5 * a * (1 + c);
      *qd = -a * w * s;
      *qdd = -2 * a * w * w * c;
      break;
    }
    case LAW_CUBIC: { /* c0 + c3 t^3 */
      double c3 = l->p[1];
      *q = l->p[0] + c3 * t * t * t;
      *qd = 3 * c3 * t * t;
      *qdd = 6 * c3 * t;
      break;
    }
  }
}

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static int cmp(const void* a, const void* b) {
  double x = *(const double*)a, y = *(const double*)b;
  return (x > y) - (x < y);
}

static double median(double* v, int n) {
  qsort(v, n, sizeof *v, cmp);
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* Every dof's generalized force from the bodies' interaction forces: cdof . cfrc_int of the
 * dof's body (motion axis rot:lin, force torque:force, both at the same com-based point). */
static inline void efforts(const mjModel* m, const mjData* d, double* out) {
  for (int k = 0; k < m->nv; k++) {
    const mjtNum* a = d->cdof + 6 * k;
    const mjtNum* f = d->cfrc_int + 6 * m->dof_bodyid[k];
    out[k] = a[0] * f[0] + a[1] * f[1] + a[2] * f[2] + a[3] * f[3] + a[4] * f[4] + a[5] * f[5];
  }
}

static void set_load(const mjModel* m, mjData* d, int body, const double* force) {
  mju_zero(d->xfrc_applied, 6 * m->nbody);
  d->xfrc_applied[6 * body + 0] = force[0];
  d->xfrc_applied[6 * body + 1] = force[1];
  d->xfrc_applied[6 * body + 2] = force[2];
}

static int check_model(const mjModel* m, mjData* d, const spec* s, int load) {
  int bad = 0;
  double mass = mj_getTotalmass(m);
  double dm = fabs(mass - s->total_mass);
  int ok = dm <= 1e-9 * (1 + s->total_mass);
  bad |= !ok;
  printf("check: total mass: MuJoCo %.10g kg, URDF %.10g kg: %s\n", mass, s->total_mass,
         ok ? "same" : "DIFFERENT");

  /* Held still at q: zero velocity and acceleration. */
  mju_zero(d->qvel, m->nv);
  mju_zero(d->qacc, m->nv);
  for (int i = 0; i < s->nholds; i++) {
    int j = mj_name2id(m, mjOBJ_JOINT, s->holds[i].joint);
    d->qpos[m->jnt_qposadr[j]] = s->holds[i].q;
  }
  mju_zero(d->xfrc_applied, 6 * m->nbody);
  mj_inverse(m, d);
  double tau_g[MAXJ], mjj[MAXJ], tau_gf[MAXJ];
  for (int k = 0; k < m->nv; k++) {
    tau_g[k] = d->qfrc_inverse[k];
    mjj[k] = d->qM[m->dof_Madr[k]];
  }
  set_load(m, d, load, s->force);
  mj_inverse(m, d);
  mj_rnePostConstraint(m, d);
  efforts(m, d, tau_gf);

  printf("check: held still at q (URDF values from benches/peers/prepare.py; force at %s)\n",
         s->load);
  printf("  %-22s %10s %14s %14s %14s %14s %12s %12s\n", "joint", "q", "tau_g MuJoCo",
         "tau_g URDF", "tau_g+F MuJoCo", "tau_g+F URDF", "M_jj MuJoCo", "M_jj URDF");
  double worst = 0;
  for (int i = 0; i < s->nholds; i++) {
    const hold* h = &s->holds[i];
    int k = m->jnt_dofadr[mj_name2id(m, mjOBJ_JOINT, h->joint)];
    /* Long chains: the first 6 and the last 2 joints are printed, all are compared. */
    if (s->nholds <= 10 || i < 6 || i >= s->nholds - 2)
      printf("  %-22s %10.5f %14.8f %14.8f %14.8f %14.8f %12.8f %12.8f\n", h->joint, h->q,
             tau_g[k], h->tau_g, tau_gf[k], h->tau_gf, mjj[k], h->mjj);
    else if (i == 6)
      printf("  ... (%d more joints, compared but not printed)\n", s->nholds - 8);
    double e[3] = {fabs(tau_g[k] - h->tau_g) / (1 + fabs(h->tau_g)),
                   fabs(tau_gf[k] - h->tau_gf) / (1 + fabs(h->tau_gf)),
                   fabs(mjj[k] - h->mjj) / (1 + fabs(h->mjj))};
    for (int c = 0; c < 3; c++)
      if (e[c] > worst) worst = e[c];
  }
  ok = worst <= 1e-8;
  bad |= !ok;
  printf("check: held-still efforts and mass-matrix diagonal: largest relative difference "
         "%.2e: %s\n",
         worst, ok ? "same model" : "DIFFERENT");
  return bad;
}

int main(int argc, char** argv) {
  if (argc < 3) {
    fprintf(stderr, "usage: %s MODEL.urdf MODEL.spec [STEPS|auto [REPEATS [SECONDS]]]\n",
            argv[0]);
    return 1;
  }
  long steps = argc > 3 && strcmp(argv[3], "auto") ? atol(argv[3]) : 0; /* 0: auto */
  int repeats = argc > 4 ? atoi(argv[4]) : 5;
  double seconds = argc > 5 ? atof(argv[5]) : 0.5;
  if (steps < 0 || repeats < 1 || repeats > 100 || !(seconds > 0)) die("bad arguments", NULL);
  spec* s = calloc(1, sizeof *s);
  read_spec(argv[2], s);

  char err[1000] = "";
  mjModel* m = mj_loadXML(argv[1], NULL, err, sizeof err);
  if (!m) die("MuJoCo could not load the model: ", err);
  if (err[0]) printf("MuJoCo warning: %s\n", err);
  mjData* d = mj_makeData(m);
  m->opt.timestep = s->dt;

  const char* name = strrchr(argv[1], '/');
  name = name ? name + 1 : argv[1];
  char label[256];
  snprintf(label, sizeof label, "%s", name);
  char* dot = strrchr(label, '.');
  if (dot) *dot = 0;

  printf("MuJoCo %s: %s: nq %d, nv %d, bodies %d (world included), joints %d, dt %g s\n",
         mj_versionString(), label, m->nq, m->nv, m->nbody, m->njnt, s->dt);
  if (m->nv != s->nlaws || m->nq != s->nlaws || m->nv > MAXJ)
    die("the model's joints are not the spec's one-dof joints", NULL);
  for (int i = 0; i < s->nlaws; i++) {
    law* l = &s->laws[i];
    int j = mj_name2id(m, mjOBJ_JOINT, l->joint);
    if (j < 0) die("no such joint in the MuJoCo model: ", l->joint);
    if (m->jnt_type[j] != mjJNT_HINGE && m->jnt_type[j] != mjJNT_SLIDE)
      die("not a hinge or slide joint: ", l->joint);
    l->qadr = m->jnt_qposadr[j];
    l->dadr = m->jnt_dofadr[j];
  }
  int load = mj_name2id(m, mjOBJ_BODY, s->load);
  if (load < 0) die("no such body in the MuJoCo model: ", s->load);

  int bad = check_model(m, d, s, load);

  /* Time wraps every `wrap` steps (the seed's laws hold on [0, 0.5] s only); the free run of
   * mj_step restarts every `reset` steps. */
  long wrap = lround(s->period / s->dt);
  long reset = lround(fmin(s->period, 1.0) / s->dt);
  if (wrap < 1) wrap = 1;
  if (reset < 1) reset = 1;

  double* eff = calloc(m->nv, sizeof *eff);
  double* q0 = calloc(m->nq, sizeof *q0);
  double* v0 = calloc(m->nv, sizeof *v0);
  for (int i = 0; i < s->nlaws; i++) {
    double q = 0, qd = 0, qdd = 0;
    law_eval(&s->laws[i], 0.0, &q, &qd, &qdd);
    q0[s->laws[i].qadr] = q;
    v0[s->laws[i].dadr] = qd;
  }
  double t_inv[100], t_step[100];
  volatile double sink = 0;
  double checksum = 0;

  /* Warm-up, untimed; it also sizes the runs when STEPS is auto (the slower of the two
   * loops, mj_inverse or mj_step, sets the count). */
  {
    long n = 200;
    double t0 = now();
    for (long i = 0; i < n; i++) {
      mj_inverse(m, d);
      mj_rnePostConstraint(m, d);
    }
    double t_inverse = (now() - t0) / n;
    t0 = now();
    for (long i = 0; i < n; i++) mj_step(m, d);
    double t_fwd = (now() - t0) / n;
    if (steps == 0) {
      steps = lround(seconds / fmax(t_inverse, t_fwd));
      steps = steps < 2000 ? 2000 : steps > 200000 ? 200000 : steps;
    }
  }

  for (int r = 0; r < repeats; r++) {
    double acc = 0;
    double t0 = now();
    for (long i = 0; i < steps; i++) {
      double t = (double)(i % wrap) * s->dt;
      for (int k = 0; k < s->nlaws; k++) {
        const law* l = &s->laws[k];
        law_eval(l, t, &d->qpos[l->qadr], &d->qvel[l->dadr], &d->qacc[l->dadr]);
      }
      set_load(m, d, load, s->force);
      mj_inverse(m, d);
      mj_rnePostConstraint(m, d);
      efforts(m, d, eff);
      acc += eff[0] + eff[m->nv - 1] + d->cfrc_int[6 * load + 5];
    }
    t_inv[r] = (now() - t0) / steps * 1e6;
    sink = acc;
    checksum += acc;
  }

  for (int r = 0; r < repeats; r++) {
    double acc = 0;
    mju_copy(d->qpos, q0, m->nq);
    mju_copy(d->qvel, v0, m->nv);
    mju_zero(d->qacc_warmstart, m->nv);
    set_load(m, d, load, s->force);
    double t0 = now();
    for (long i = 0; i < steps; i++) {
      if (i % reset == 0) {
        mju_copy(d->qpos, q0, m->nq);
        mju_copy(d->qvel, v0, m->nv);
        d->time = 0;
      }
      mj_step(m, d);
      acc += d->qpos[m->nq - 1];
    }
    t_step[r] = (now() - t0) / steps * 1e6;
    sink = acc;
    checksum += acc;
  }
  int nwarn = 0;
  for (int w = 0; w < mjNWARNING; w++) nwarn += d->warning[w].number;

  printf("inverse+rnePostConstraint, us/step, %d repeats of %ld steps:", repeats, steps);
  for (int r = 0; r < repeats; r++) printf(" %.3f", t_inv[r]);
  printf("\nmj_step, us/step, %d repeats of %ld steps:", repeats, steps);
  for (int r = 0; r < repeats; r++) printf(" %.3f", t_step[r]);
  printf("\nchecksum %.6e, MuJoCo warnings during the runs: %d\n", checksum + 0 * sink, nwarn);
  double mi = median(t_inv, repeats), ms = median(t_step, repeats);
  printf("RESULT %s inverse_us %.4f step_us %.4f check %s\n", label, mi, ms,
         bad ? "DIFFERENT" : "same");

  free(eff);
  free(q0);
  free(v0);
  free(s);
  mj_deleteData(d);
  mj_deleteModel(m);
  return bad ? 2 : 0;
}
