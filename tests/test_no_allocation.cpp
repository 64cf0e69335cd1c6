// No heap allocation inside a control step or a plant period: a counting replacement of the
// global operator new watches a stretch of the closed loop.
#include <atomic>
#include <cstdlib>
#include <new>

#include <gtest/gtest.h>

#include "hydroarc/bench/core/runner.hpp"
#include "hydroarc/plant/sensors.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace hydroarc {
namespace {

TEST(NoAllocation, ControlStepsAndPlantPeriods) {
  const StudyConfig c;
  const SampledPlant plant(c.plant, Posture::B);
  const ActuatorModel model = ActuatorModel::FromModel(c.model);
  const auto trajectory = MakeSine(c.trajectories.sine);
  Sensors sensors(c.plant.sensors);
  for (const auto& entry : Registry()) {
    const auto ctrl = MakeController(entry, c.controllers, model, c.model.command_limit_V, plant.period());
    SampledState s;
    s.x = plant.joint().RestState(0.0, 5.15e6);
    ControlLog log;
    ControlInput in{0.0, sensors.Sample(s.x), trajectory->Evaluate(0.0)};
    ctrl->Reset(in);
    const long before = g_allocations.load();
    for (int k = 0; k < 3000; ++k) {
      in = {s.t, sensors.Sample(s.x), trajectory->Evaluate(s.t)};
      plant.Step(s, ctrl->Step(in, log));
    }
    EXPECT_EQ(g_allocations.load() - before, 0) << entry.name;
    EXPECT_GT(s.t, 2.9);
  }
  // The counter does count: a vector allocates.
  const long before = g_allocations.load();
  std::vector<double> v(10);
  EXPECT_GT(g_allocations.load() - before, 0);
}

}  // namespace
}  // namespace hydroarc
