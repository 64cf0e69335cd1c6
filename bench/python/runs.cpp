// The runs: the open loop, one set, a study, a sweep; results as dicts of numpy arrays.

#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <optional>
#include <vector>

#include "bindings.hpp"
#include "python_controller.hpp"
#include "hydroarc/bench/core/outputs.hpp"
#include "hydroarc/bench/core/runner.hpp"
#include "hydroarc/bench/core/study_config.hpp"
#include "hydroarc/bench/population/sweep.hpp"
#include "hydroarc/reports/sweep.hpp"

namespace hydroarc::python {

namespace {

template <class T, class Get> py::array_t<double> Column(const std::vector<T>& rows, Get get) {
  py::array_t<double> a(static_cast<py::ssize_t>(rows.size()));
  auto m = a.mutable_unchecked<1>();
  for (std::size_t i = 0; i < rows.size(); ++i) m(static_cast<py::ssize_t>(i)) = get(rows[i]);
  return a;
}

py::dict MetricsDict(const RunResult& r) {
  py::dict d;
  d["set"] = r.set;
  d["controller"] = r.controller;
  d["mu_rad"] = r.metrics.mu_rad;
  d["max_rad"] = r.metrics.max_rad;
  d["sigma_rad"] = r.metrics.sigma_rad;
  d["rms_rad"] = r.metrics.rms_rad;
  d["mean_e_rad"] = r.metrics.mean_e_rad;
  d["limit_cycle"] = r.oscillation.limit_cycle;
  d["oscillation_Hz"] = r.oscillation.frequency_Hz;
  d["oscillation_amp_rad"] = r.oscillation.amplitude_rad;
  d["diverged"] = r.divergence.diverged;
  d["status"] = r.divergence.diverged ? "diverged" : "ok";  // as metrics.csv's column
  d["diverged_at_s"] = r.divergence.time_s;
  d["reason"] = r.divergence.reason;
  return d;
}

py::dict RunDict(const RunResult& r) {
  py::dict d = MetricsDict(r);
  if (!r.trace.empty()) {
    py::dict t;
    // Every column a trace file has, by the same names (kTraceColumns), then the channels.
    constexpr std::size_t kColumns = std::size(kTraceColumns);
    std::vector<py::array_t<double>> columns;
    for (std::size_t i = 0; i < kColumns; ++i) columns.emplace_back(static_cast<py::ssize_t>(r.trace.size()));
    for (std::size_t k = 0; k < r.trace.size(); ++k) {
      const auto row = TraceValues(r.trace[k]);
      for (std::size_t i = 0; i < kColumns; ++i) columns[i].mutable_at(static_cast<py::ssize_t>(k)) = row[i];
    }
    for (std::size_t i = 0; i < kColumns; ++i) t[py::str(std::string(kTraceColumns[i]))] = columns[i];
    // The controller's log channels by the names it declared (ARC: theta1..theta7).
    for (std::size_t i = 0; i < r.channels.size(); ++i) {
      py::array_t<double> column(static_cast<py::ssize_t>(r.trace.size()));
      auto out = column.mutable_unchecked<1>();
      for (std::size_t k = 0; k < r.trace.size(); ++k) out(static_cast<py::ssize_t>(k)) = r.ChannelsAt(k)[i];
      t[py::str(r.channels[i])] = column;
    }
    d["trace"] = t;
  }
  return d;
}

Posture ParsePosture(const std::string& s) {
  if (s == "A" || s == "a") return Posture::A;
  if (s == "B" || s == "b") return Posture::B;
  throw py::value_error("posture '" + s + "' is not A or B");
}

// simulate(config, volts, posture, initial_angle_rad): the open loop, its columns as arrays.
py::dict Simulate(const StudyConfig& c, py::array_t<double, py::array::c_style | py::array::forcecast> volts,
                  const std::string& posture, double q0) {
  const auto v = volts.unchecked<1>();
  std::vector<double> u(static_cast<std::size_t>(v.shape(0)));
  for (py::ssize_t i = 0; i < v.shape(0); ++i) u[static_cast<std::size_t>(i)] = v(i);
  OpenLoopResult r;
  const PlantParams plant = c.plant;  // the Python object may change while the GIL is released
  const Posture pose = ParsePosture(posture);
  {
    InFlight in_flight;
    py::gil_scoped_release release;
    r = RunOpenLoop(plant, pose, u, q0);
  }
  py::dict d;
  for (const OpenLoopColumn& col : OpenLoopColumns()) d[col.name] = Column<OpenLoopRow>(r.rows, col.get);
  d["diverged"] = r.divergence.diverged;
  d["reason"] = r.divergence.reason;
  return d;
}

// run(config, set, controller, trace, name): a registered controller by name (without the GIL)
// or a Python object (which needs it).
py::dict Run(const StudyConfig& c, int set, py::object controller, bool trace, const std::string& name) {
  if (set < 1 || set > kNumSets) throw py::value_error("set must be 1, 2, 3 or 4");
  if (py::isinstance<py::str>(controller)) {
    const std::string n = controller.cast<std::string>();
    const StudyConfig copy = c;  // the Python object may change while the GIL is released
    RunResult r;
    {
      InFlight in_flight;
      py::gil_scoped_release release;
      r = Checked([&] { return RunClosedLoop(copy, set, n, trace); });
    }
    return RunDict(r);
  }
  PythonController ctrl(controller, name);
  const RunResult r = RunClosedLoop(c, set, name, ctrl, trace);
  ctrl.RaiseIfFailed();
  return RunDict(r);
}

// study(config, controllers, threads): one metrics dict per run.
py::list Study(const StudyConfig& c, std::optional<std::vector<std::string>> names, unsigned threads) {
  std::vector<RunResult> runs;
  const StudyConfig copy = c;
  {
    InFlight in_flight;
    py::gil_scoped_release release;
    runs = Checked([&] { return RunStudy(copy, names ? *names : ControllerNameList(), false, threads); });
  }
  py::list l;
  for (const auto& r : runs) l.append(MetricsDict(r));
  return l;
}

// A sweep's runs.csv as arrays (and the controller of each run as a list).
py::dict SweepDict(const reports::SweepData& d, const std::string& out) {
  py::list controller;
  py::array_t<double> plant(static_cast<py::ssize_t>(d.runs.size())), set(plant.size()), mu(plant.size()),
      max(plant.size()), ok(plant.size());
  auto P = plant.mutable_unchecked<1>(), S = set.mutable_unchecked<1>(), MU = mu.mutable_unchecked<1>(),
       MX = max.mutable_unchecked<1>(), OK = ok.mutable_unchecked<1>();
  for (std::size_t i = 0; i < d.runs.size(); ++i) {
    const auto& r = d.runs[i];
    const auto k = static_cast<py::ssize_t>(i);
    P(k) = static_cast<double>(r.plant);
    S(k) = r.set;
    MU(k) = r.mu;
    MX(k) = r.max;
    OK(k) = r.ok;
    controller.append(d.controllers[r.controller]);
  }
  py::dict res;
  res["plant"] = plant;
  res["set"] = set;
  res["controller"] = controller;
  res["mu_rad"] = mu;
  res["max_rad"] = max;
  res["ok"] = ok;
  res["dir"] = out;
  return res;
}

// sweep(plants, seed, out, base, ranges, threads): `hydroarc sweep` into out, read back.
py::dict Sweep(std::size_t plants, std::uint64_t seed, const std::string& out, std::optional<StudyConfig> base,
               std::optional<std::string> ranges, unsigned threads) {
  const StudyConfig b = base ? *base : DefaultStudyConfig();
  if (ranges) RequireRegularFile(*ranges, "sweep(ranges=)");
  {
    InFlight in_flight;
    py::gil_scoped_release release;
    Checked([&] {
      const SweepSpec spec = MakeSweepSpecFromFile(b, ranges.value_or(""), seed, plants);
      return RunSweep(spec, {threads, {}, false}, out);
    });
  }
  return SweepDict(reports::ReadSweep(out), out);
}

}  // namespace

void BindRuns(py::module_& m) {
  m.def("simulate", &Simulate, py::arg("config"), py::arg("volts"), py::arg("posture") = "B",
        py::arg("initial_angle_rad") = 0.0,
        "open loop: one voltage per sample (zero-order hold); the true and the measured signals as numpy arrays");
  m.def("run", &Run, py::arg("config"), py::arg("set"), py::arg("controller"), py::arg("trace") = false,
        py::arg("name") = "python",
        "one set (1-4) with a registered controller (by name) or a Python object with reset(input) and "
        "step(input) -> volts; returns the metrics (and the trace's columns as numpy arrays if trace=True)");
  m.def("study", &Study, py::arg("config"), py::arg("controllers") = py::none(), py::arg("threads") = 0,
        "every controller (default: all registered) on Sets 1-4; one metrics dict per run");
  m.def("sweep", &Sweep, py::arg("plants"), py::arg("seed") = 1, py::arg("out"), py::arg("base") = py::none(),
        py::arg("ranges") = py::none(), py::arg("threads") = 0,
        "`hydroarc sweep` into OUT (the shipped ranges unless `ranges` names a file); every run's metrics as numpy "
        "arrays");
}

}  // namespace hydroarc::python
