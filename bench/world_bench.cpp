// hilsim-bench-world: what the synthetic world costs (docs/performance.md).
//   contact query per vehicle per step (clear of everything, and in contact),
//   rays per second, a whole sim step of 15 and 100 vehicles in obstacles.xml
//   (real time at 250 Hz needs < 4 ms per step on one core), and the world
//   protocol's round trip to a hilsim-world on loopback.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "math/random.h"
#include "runtime/remote_world.h"
#include "runtime/world_server.h"
#include "sim/collision_shape.h"
#include "world/contact_reaction.h"
#include "world/world.h"

namespace {

using namespace hilsim;

world::WorldConfig obstacles() {
  world::WorldConfig c;
  c.file = world::find_world_file("obstacles.xml", "");
  return c;
}

std::vector<world::VehicleEntry> fleet(int n) {
  std::vector<world::VehicleEntry> v;
  const sim::CollisionShape shape = sim::load_collision_shape("x500");
  for (int i = 0; i < n; ++i) {
    world::VehicleEntry e;
    e.name = "v" + std::to_string(i);
    e.shape = shape;
    e.initial.p_ned_m = Vec3(2.0 * (i / 10), 2.0 * (i % 10), 0);
    v.push_back(e);
  }
  return v;
}

// a vehicle flying about the open square at 5 m: the common case, nothing near
void BM_ContactQueryClear(benchmark::State& state) {
  const world::World w(obstacles(), fleet(1));
  auto view = w.make_view(0);
  sim::RigidBodyState x;
  double t = 0;
  for (auto _ : state) {
    t += 0.004;
    x.p_ned_m = Vec3(8 * std::sin(0.3 * t), 8 * std::cos(0.2 * t), -5);
    view->set_time(s_to_ns(t));
    view->set_vehicle_state(s_to_ns(t), x);
    benchmark::DoNotOptimize(view->collide());
  }
  state.SetLabel("obstacles.xml, 1 vehicle, nothing within reach");
}
BENCHMARK(BM_ContactQueryClear);

// rotor discs and arms in wall_north: narrow phase on several pairs, then the reaction
void BM_ContactQueryInContact(benchmark::State& state) {
  const auto v = fleet(1);
  const world::World w(obstacles(), v);
  auto view = w.make_view(0);
  world::ContactReaction reaction(v[0].shape, 1.0 / 250);
  sim::RigidBodyState x;
  x.p_ned_m = Vec3(24.55, 0, -3);
  int contacts = 0;
  for (auto _ : state) {
    view->set_vehicle_state(0, x);
    contacts = view->collide();
    benchmark::DoNotOptimize(reaction.evaluate(0, view->contacts(), contacts, x));
  }
  state.counters["contacts"] = contacts;
}
BENCHMARK(BM_ContactQueryInContact);

void BM_Ray(benchmark::State& state) {
  const world::World w(obstacles(), fleet(1));
  auto view = w.make_view(0);
  Rng rng(3);
  for (auto _ : state) {
    const double a = rng.uniform(0, 2 * kPi), e = rng.uniform(-0.5, 0.2);
    benchmark::DoNotOptimize(
        view->raycast(Vec3(0, 0, -3), Vec3(std::cos(a) * std::cos(e), std::sin(a) * std::cos(e), -std::sin(e)), 50));
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel("mj_ray, obstacles.xml + 1 vehicle");
}
BENCHMARK(BM_Ray);

// one sim step of the whole fleet on one core: every vehicle posed, its contacts found
void BM_FleetStep(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const bool vv = state.range(1) != 0;
  world::WorldConfig c = obstacles();
  c.vehicle_collisions = vv;
  const auto v = fleet(n);
  const world::World w(c, v);
  std::vector<std::unique_ptr<world::VehicleWorld>> views;
  std::vector<world::ContactReaction> reactions;
  for (int i = 0; i < n; ++i) {
    views.push_back(w.make_view(static_cast<std::size_t>(i)));
    reactions.emplace_back(v[static_cast<std::size_t>(i)].shape, 1.0 / 250);
  }
  double t = 0;
  const auto wall0 = std::chrono::steady_clock::now();
  for (auto _ : state) {
    t += 0.004;
    for (int i = 0; i < n; ++i) {
      sim::RigidBodyState x;
      const double ph = 0.7 * i;
      x.p_ned_m = Vec3(10 * std::sin(0.2 * t + ph), 10 * std::cos(0.15 * t + ph), -2 - (i % 5));
      auto& view = *views[static_cast<std::size_t>(i)];
      view.set_time(s_to_ns(t));
      view.set_vehicle_state(s_to_ns(t), x);
      const int k = view.collide();
      benchmark::DoNotOptimize(reactions[static_cast<std::size_t>(i)].evaluate(s_to_ns(t), view.contacts(), k, x));
      benchmark::DoNotOptimize(view.ground_z_below_ned_m(x.p_ned_m));
    }
  }
  // share of one core a 250 Hz real-time run spends on the world
  const double per_step_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count() /
                            static_cast<double>(state.iterations());
  state.counters["core_at_250Hz"] = 250.0 * per_step_s;
  state.SetLabel(std::to_string(n) + " vehicles" + (vv ? ", vehicle-vehicle contacts" : ""));
}
BENCHMARK(BM_FleetStep)->Args({15, 0})->Args({15, 1})->Args({100, 0})->Args({100, 1})->Unit(benchmark::kMicrosecond);

// pose out, reaction back, through a hilsim-world on loopback (server on its own thread)
void BM_RemoteRoundTrip(benchmark::State& state) {
  runtime::WorldServerOptions o;
  o.port = 0;
  o.world = obstacles();
  o.quiet = true;
  runtime::WorldServer server(o);
  std::thread th([&] { server.run(); });
  world::proto::CreateVehicle req;
  req.name = "bench";
  req.model = "x500";
  auto link = runtime::connect_vehicle("127.0.0.1:" + std::to_string(server.control_port()), req);
  sim::RigidBodyState x;
  x.p_ned_m = Vec3(0, 0, -5);
  TimeNs t = 0;
  for (auto _ : state) {
    t += 4 * kNsPerMs;
    link->exchange(t, x, true);
  }
  state.counters["timeouts"] = static_cast<double>(link->stats().timeouts);
  server.stop();
  th.join();
}
BENCHMARK(BM_RemoteRoundTrip)->Unit(benchmark::kMicrosecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
