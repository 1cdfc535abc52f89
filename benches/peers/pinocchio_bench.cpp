/* Pinocchio's cost per step for the job kinetostat does every step, on the same model.
 *
 *   pinocchio_bench MODEL.urdf MODEL.spec [STEPS|auto [REPEATS [SECONDS]]]
 *
 * The same URDF and spec as mujoco_bench.c (benches/peers/prepare.py): the time step, one motion
 * law per joint, the loaded link and its force (world axes, at the link's origin), and the
 * reference values computed from the URDF alone.
 *
 * First the model check: total mass, and at the held-still pose every joint's effort under
 * gravity, under gravity and the force, and its diagonal mass-matrix entry, each against the
 * URDF's; exit 2 if one differs by more than 1e-8 relatively.
 *
 * Then two timings, STEPS steps, REPEATS times, the medians printed in microseconds:
 *   step: per step, q, v, a set from the laws at t, the external force expressed in the loaded
 *         link's joint frame (from the joint placement the previous call left in data.oMi:
 *         the same arithmetic as the current one, so the same cost), and pinocchio::rnea with
 *         it, which fills every joint's effort (data.tau) and every joint's 6-D transmitted
 *         force (data.f, in the joint's frame). Setting the state is timed too.
 *   rnea: the pinocchio::rnea call alone, again and again on one state and one external
 *         force (as kinetostat's benches/rnea.rs times its Rnea::compute).
 * The last line is machine-readable:
 *   RESULT <name> rnea_us <median> step_us <median>
 */
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <pinocchio/algorithm/center-of-mass.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/parsers/urdf.hpp>

namespace pin = pinocchio;

struct Law {
  std::string joint, kind;
  double p[4] = {0, 0, 0, 0};
  int iq = -1, iv = -1;
};
struct Hold {
  std::string joint;
  double q, tau_g, tau_gf, mjj;
};
struct Spec {
  double dt = 0, period = 0, total_mass = 0, force[3] = {0, 0, 0}, com[3] = {0, 0, 0};
  std::string load;
  std::vector<Law> laws;
  std::vector<Hold> holds;
};

[[noreturn]] static void die(const std::string& msg) {
  std::fprintf(stderr, "pinocchio_bench: %s\n", msg.c_str());
  std::exit(1);
}

static Spec read_spec(const char* path) {
  std::ifstream f(path);
  if (!f) die(std::string("cannot open ") + path);
  Spec s;
  std::string line;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream in(line);
    std::string key;
    in >> key;
    if (key == "dt") in >> s.dt;
    else if (key == "period") in >> s.period;
    else if (key == "total_mass") in >> s.total_mass;
    else if (key == "load") in >> s.load >> s.force[0] >> s.force[1] >> s.force[2];
    else if (key == "load_com") in >> s.com[0] >> s.com[1] >> s.com[2];
    else if (key == "law") {
      Law l;
      in >> l.joint >> l.kind;
      int n = 0;
      while (n < 4 && in >> l.p[n]) n++;
      if (!((l.kind == "sin" && n == 4) || ((l.kind == "cos2" || l.kind == "cubic") && n == 2)))
        die("bad law line: " + line);
      s.laws.push_back(l);
    } else if (key == "hold") {
      Hold h;
      if (!(in >> h.joint >> h.q >> h.tau_g >> h.tau_gf >> h.mjj)) die("bad hold line: " + line);
      s.holds.push_back(h);
    } else
      die("unknown line: " + line);
  }
  if (s.dt <= 0 || s.period <= 0 || s.load.empty() || s.laws.empty())
    die(std::string("incomplete spec ") + path);
  return s;
}

/* The same three laws as mujoco_bench.c. */
static inline void law_eval(const Law& l, double t, double& q, double& qd, double& qdd) {
  if (l.kind[0] == 's') { /* off + a sin(w t + ph) */
    double a = l.p[1], w = l.p[2], x = w * t + l.p[3];
    double s = std::sin(x), c = std::cos(x);
    q = l.p[0] + a * s;
    qd = a * w * c;
    qdd = -a * w * w * s;
  } else if (l.kind[1] == 'o') { /* a cos^2(w t) */
    double a = l.p[0], w = l.p[1], x = 2 * w * t;
    double s = std::sin(x), c = std::cos(x);
    q = 0.5 * a * (1 + c);
    qd = -a * w * s;
    qdd = -2 * a * w * w * c;
  } else { /* c0 + c3 t^3 */
    double c3 = l.p[1];
    q = l.p[0] + c3 * t * t * t;
    qd = 3 * c3 * t * t;
    qdd = 6 * c3 * t;
  }
}

static double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

/* The load (world axes, at the point `at` of the frame: the link's centre of mass, as in
 * MuJoCo) as a force on its joint, in the joint's frame, from the joint placement in data.oMi. */
static inline void set_load(const pin::Model& m, const pin::Data& d, pin::FrameIndex frame,
                            const Eigen::Vector3d& at, const Eigen::Vector3d& f,
                            std::vector<pin::Force>& fext) {
  const pin::JointIndex j = m.frames[frame].parentJoint;
  for (auto& x : fext) x.setZero();
  const pin::SE3& oMi = d.oMi[j];
  const Eigen::Vector3d p = m.frames[frame].placement.act(at); /* in the joint frame */
  const Eigen::Vector3d fl = oMi.rotation().transpose() * f;
  fext[j].linear() = fl;
  fext[j].angular() = p.cross(fl);
}

int main(int argc, char** argv) {
  if (argc < 3) die("usage: pinocchio_bench MODEL.urdf MODEL.spec [STEPS|auto [REPEATS [SECONDS]]]");
  long steps = argc > 3 && std::strcmp(argv[3], "auto") ? std::atol(argv[3]) : 0;
  int repeats = argc > 4 ? std::atoi(argv[4]) : 5;
  double seconds = argc > 5 ? std::atof(argv[5]) : 0.5;
  if (steps < 0 || repeats < 1 || repeats > 100 || !(seconds > 0)) die("bad arguments");
  Spec s = read_spec(argv[2]);
  pin::Model m;
  pin::urdf::buildModel(argv[1], m);
  pin::Data d(m);
  std::string label = argv[1];
  label = label.substr(label.find_last_of('/') + 1);
  label = label.substr(0, label.find_last_of('.'));
  std::printf("Pinocchio %s: %s: nq %d, nv %d, joints %d (universe included)\n",
              PINOCCHIO_VERSION, label.c_str(), m.nq, m.nv, (int)m.njoints);
  if ((size_t)m.nv != s.laws.size() || (size_t)m.nq != s.laws.size())
    die("the model's joints are not the spec's one-dof joints");
  for (auto& l : s.laws) {
    if (!m.existJointName(l.joint)) die("no such joint in the Pinocchio model: " + l.joint);
    const pin::JointIndex j = m.getJointId(l.joint);
    l.iq = m.idx_qs[j];
    l.iv = m.idx_vs[j];
  }
  if (!m.existFrame(s.load)) die("no such link in the Pinocchio model: " + s.load);
  const pin::FrameIndex load = m.getFrameId(s.load);
  const Eigen::Vector3d force(s.force[0], s.force[1], s.force[2]);
  const Eigen::Vector3d at(s.com[0], s.com[1], s.com[2]);
  std::vector<pin::Force> fext(m.njoints, pin::Force::Zero());

  /* The model check. */
  int bad = 0;
  /* Every body's mass, the root's too (computeTotalMass leaves out what is welded to the
   * universe, inertias[0]). */
  double mass = 0;
  for (const auto& in : m.inertias) mass += in.mass();
  bool ok = std::fabs(mass - s.total_mass) <= 1e-9 * (1 + s.total_mass);
  bad |= !ok;
  std::printf("check: total mass: Pinocchio %.10g kg, URDF %.10g kg: %s\n", mass, s.total_mass,
              ok ? "same" : "DIFFERENT");
  Eigen::VectorXd q = pin::neutral(m), v = Eigen::VectorXd::Zero(m.nv), a = v;
  for (const auto& h : s.holds) q[m.idx_qs[m.getJointId(h.joint)]] = h.q;
  Eigen::VectorXd tau_g = pin::rnea(m, d, q, v, a);
  pin::forwardKinematics(m, d, q);
  set_load(m, d, load, at, force, fext);
  Eigen::VectorXd tau_gf = pin::rnea(m, d, q, v, a, fext);
  pin::crba(m, d, q);
  double worst = 0;
  for (const auto& h : s.holds) {
    int k = m.idx_vs[m.getJointId(h.joint)];
    double e[3] = {std::fabs(tau_g[k] - h.tau_g) / (1 + std::fabs(h.tau_g)),
                   std::fabs(tau_gf[k] - h.tau_gf) / (1 + std::fabs(h.tau_gf)),
                   std::fabs(d.M(k, k) - h.mjj) / (1 + std::fabs(h.mjj))};
    for (double x : e) worst = std::max(worst, x);
  }
  ok = worst <= 1e-8;
  bad |= !ok;
  std::printf("check: held-still efforts (with and without the force at %s) and mass-matrix "
              "diagonal: largest relative difference %.2e: %s\n",
              s.load.c_str(), worst, ok ? "same model" : "DIFFERENT");

  long wrap = std::max(1L, std::lround(s.period / s.dt));
  auto step = [&](long i) {
    double t = (double)(i % wrap) * s.dt;
    for (const auto& l : s.laws) law_eval(l, t, q[l.iq], v[l.iv], a[l.iv]);
    set_load(m, d, load, at, force, fext);
    pin::rnea(m, d, q, v, a, fext);
    return d.tau[0] + d.tau[m.nv - 1] + d.f[m.frames[load].parentJoint].linear()[2];
  };
  volatile double sink = 0;
  {
    const long n = 200;
    double t0 = now();
    for (long i = 0; i < n; i++) sink = sink + step(i);
    double per = (now() - t0) / n;
    if (steps == 0) steps = std::clamp(std::lround(seconds / per), 2000L, 200000L);
  }
  auto median = [&](auto&& body) {
    std::vector<double> times;
    double checksum = 0;
    for (int r = 0; r < repeats; r++) {
      double acc = 0, t0 = now();
      for (long i = 0; i < steps; i++) acc += body(i);
      times.push_back((now() - t0) / steps * 1e6);
      sink = acc;
      checksum += acc;
    }
    std::sort(times.begin(), times.end());
    return std::make_pair(times[times.size() / 2], checksum);
  };
  auto [med_step, sum_step] = median(step);
  /* One state (t = 0.123 s of the laws, wrapped into the period) and its load, then the call. */
  step(std::lround(0.123 / s.dt) % wrap);
  auto [med_rnea, sum_rnea] = median([&](long) {
    pin::rnea(m, d, q, v, a, fext);
    return d.tau[0] + d.f[m.frames[load].parentJoint].linear()[2];
  });
  std::printf("step (laws, load, rnea), %ld steps x %d: median %.3f us (checksum %.6e)\n",
              steps, repeats, med_step, sum_step);
  std::printf("rnea alone, %ld calls x %d: median %.3f us (checksum %.6e)\n", steps, repeats,
              med_rnea, sum_rnea);
  std::printf("RESULT %s rnea_us %.4f step_us %.4f\n", label.c_str(), med_rnea, med_step);
  return bad ? 2 : 0;
}
