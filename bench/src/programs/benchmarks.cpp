// Google Benchmark: the control step, the plant, the closed loop, the study, identification,
// and the accuracy-versus-cost table of the integration sub-step. `make bench` runs it and
// writes results/bench.json. Speed is measured here, never asserted in a test.

#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <thread>

#include "hydroarc/bench/core/identify.hpp"
#include "hydroarc/bench/core/runner.hpp"
#include "hydroarc/bench/population/sweep.hpp"

namespace hydroarc {
namespace {

const StudyConfig& Config() {
  static const StudyConfig c = [] {
    StudyConfig s;
    SeedControllers(s.controllers, {Identify(s, std::nullopt).theta0});
    return s;
  }();
  return c;
}

// A realistic input sequence: the sine reference with small errors and plausible pressures.
std::vector<ControlInput> Inputs(std::size_t n) {
  const auto ref = MakeSine(Config().trajectories.sine);
  std::vector<ControlInput> v(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = 1.0 + 1e-3 * static_cast<double>(k);
    v[k].t = t;
    v[k].ref = ref->Evaluate(t);
    v[k].y = {v[k].ref.q + 1e-4 * std::sin(37.0 * t), 4.2e6 + 2e5 * std::sin(t), 5.9e6 - 2e5 * std::sin(t), 1e7};
  }
  return v;
}

void BM_ControlStep(benchmark::State& state, const std::string& name) {
  const StudyConfig& c = Config();
  const ActuatorModel model = ActuatorModel::FromModel(c.model);
  const auto ctrl = MakeController(*FindController(name), c.controllers, model, c.model.command_limit_V, 1e-3);
  const auto inputs = Inputs(4096);
  ctrl->Reset(inputs.front());
  ControlLog log;
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(ctrl->Step(inputs[k], log));
    k = (k + 1) & 4095;
  }
}
BENCHMARK_CAPTURE(BM_ControlStep, arc, std::string("arc"));
BENCHMARK_CAPTURE(BM_ControlStep, drc, std::string("drc"));
BENCHMARK_CAPTURE(BM_ControlStep, pid, std::string("pid"));
BENCHMARK_CAPTURE(BM_ControlStep, ffpid, std::string("ffpid"));
BENCHMARK_CAPTURE(BM_ControlStep, esobs, std::string("esobs"));
BENCHMARK_CAPTURE(BM_ControlStep, adrc, std::string("adrc"));
BENCHMARK_CAPTURE(BM_ControlStep, pfpi, std::string("pfpi"));

void BM_PlantDerivative(benchmark::State& state) {
  const HydraulicJoint joint(Config().plant, Posture::B);
  JointState x = joint.RestState(0.1, 5e6);
  x[kQdot] = 0.3;
  x[kXv] = 0.1;
  for (auto _ : state) {
    benchmark::DoNotOptimize(joint.Derivative(1.0, x, 1.0));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_PlantDerivative);

void BM_PlantPeriod(benchmark::State& state) {
  const SampledPlant plant(Config().plant, Posture::B);
  SampledState s;
  s.x = plant.joint().RestState(0.0, 5.15e6);
  double u = 0.5;
  for (auto _ : state) {
    plant.Step(s, u);
    u = -u;  // keep it near the centre
    benchmark::DoNotOptimize(s.x);
  }
  state.counters["substeps"] = Config().plant.sampling.substeps;
}
BENCHMARK(BM_PlantPeriod);

// A whole closed-loop run of ARC on one set, on one core; real-time factor as a counter.
void BM_ClosedLoopArc(benchmark::State& state) {
  const int set = static_cast<int>(state.range(0));
  double simulated = 0, steps = 0;
  for (auto _ : state) {
    const RunResult r = RunClosedLoop(Config(), set, "arc", false);
    benchmark::DoNotOptimize(r.metrics.mu_rad);
    simulated += MakeTrajectory(Config(), set)->duration();
    steps = r.rk4_steps_per_period;
  }
  state.counters["real_time_factor"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
  state.counters["rk4_steps_per_period"] = steps;
}
BENCHMARK(BM_ClosedLoopArc)->DenseRange(1, 4)->Unit(benchmark::kMillisecond);

void BM_Study(benchmark::State& state) {
  const unsigned threads = static_cast<unsigned>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(RunStudy(Config(), ControllerNameList(), false, threads));
}
BENCHMARK(BM_Study)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// The sweep's throughput: 16 plants drawn from the shipped ranges, each identified and run on
// every controller and set (metrics only), files streamed to a scratch directory.
void BM_SweepPlants(benchmark::State& state) {
  constexpr std::size_t kPlants = 16;
  const unsigned threads = static_cast<unsigned>(state.range(0));
  const SweepSpec spec = MakeSweepSpec(Config(), DefaultSweepRanges(), "shipped", 1, kPlants);
  const auto dir = std::filesystem::temp_directory_path() / "hydroarc_bench_sweep";
  for (auto _ : state) RunSweep(spec, {threads, {}, false}, dir);
  std::filesystem::remove_all(dir);
  state.counters["plants_per_s"] =
      benchmark::Counter(static_cast<double>(kPlants * state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SweepPlants)->Arg(1)->Arg(2)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

void BM_IdentifyOls(benchmark::State& state) {
  const IdentificationRecord r = RunExcitation(Config().plant, Config().identification);
  for (auto _ : state) benchmark::DoNotOptimize(FitOls(BuildRegression(r, Config().model, Config().identification)));
}
BENCHMARK(BM_IdentifyOls)->Unit(benchmark::kMillisecond);

void BM_IdentifyCeres(benchmark::State& state) {
  const IdentificationRecord r = RunExcitation(Config().plant, Config().identification);
  const FilteredRegression reg = BuildRegression(r, Config().model, Config().identification);
  const Estimate start = FitOls(reg);
  for (auto _ : state) benchmark::DoNotOptimize(FitCeres(reg, start));
}
BENCHMARK(BM_IdentifyCeres)->Unit(benchmark::kMillisecond);

// Accuracy versus cost of the RK4 step: the ARC study (all four sets) with at least N steps
// per period against a reference with 100 (h = 10 µs). Counters: the largest relative
// change of μ, M and σ over the sets. range(1) picks what quantises: 0 = the default
// sensors; 1 = ideal sensors (no noise, no encoder or pressure quantisation); 2 = ideal
// sensors and no D/A quantisation either. With any quantisation the closed loop is chaotic
// at the 1% level (a 1e-12 rad change of the state flips a count some time later and the run
// goes its own way), which hides the integration error; 2 measures the integrator alone.
void BM_SubstepAccuracy(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int mode = static_cast<int>(state.range(1));
  StudyConfig c = Config();
  if (mode >= 1) {
    c.plant.sensors.angle_noise_rad = c.plant.sensors.angle_resolution_rad = c.plant.sensors.pressure_noise_Pa = 0;
    c.plant.sensors.pressure_bits = 24;
  }
  if (mode >= 2) {
    c.plant.valve.dac_bits = 52;  // beyond the config's range on purpose: a D/A step of 4e-15 V
    c.plant.sensors.pressure_bits = 52;
  }
  StudyConfig ref_config = c;
  ref_config.plant.sampling.substeps = 100;
  const std::vector<RunResult> reference = RunStudy(ref_config, {"arc"}, false, 0);
  c.plant.sampling.substeps = n;
  std::vector<RunResult> runs;
  for (auto _ : state) runs = RunStudy(c, {"arc"}, false, 1);
  double d_mu = 0, d_max = 0, d_sigma = 0;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const Metrics &a = runs[i].metrics, &b = reference[i].metrics;
    d_mu = std::max(d_mu, std::abs(a.mu_rad / b.mu_rad - 1));
    d_max = std::max(d_max, std::abs(a.max_rad / b.max_rad - 1));
    d_sigma = std::max(d_sigma, std::abs(a.sigma_rad / b.sigma_rad - 1));
    if (runs[i].divergence.diverged) d_mu = d_max = d_sigma = INFINITY;
  }
  state.counters["rel_err_mu"] = d_mu;
  state.counters["rel_err_M"] = d_max;
  state.counters["rel_err_sigma"] = d_sigma;
}
BENCHMARK(BM_SubstepAccuracy)->ArgsProduct({{1, 2, 3, 4, 5, 10, 20}, {2, 1, 0}})->ArgNames({"substeps", "quantisation_off"})
    ->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
}  // namespace hydroarc

BENCHMARK_MAIN();
