// The `hydroarc` Python module (pybind11): configs, the open loop into numpy arrays, a set, a
// study or a sweep with their metrics, plug-ins, and controllers written in Python running in
// the same closed loop as the C++ ones. Runs of C++ controllers release the GIL; a Python
// controller's run holds it (its step is Python code). README.md, "Python", shows it in use.

#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <cmath>
#include <exception>
#include <filesystem>
#include <limits>
#include <sstream>

#include "hydroarc/bench/config_io.hpp"
#include "hydroarc/bench/identify.hpp"
#include "hydroarc/bench/outputs.hpp"
#include "hydroarc/bench/plugins.hpp"
#include "hydroarc/bench/runner.hpp"
#include "hydroarc/bench/study_config.hpp"
#include "hydroarc/bench/sweep.hpp"
#include "hydroarc/common/velocity_filter.hpp"
#include "hydroarc/reports/sweep.hpp"
#include "hydroarc/version.hpp"

namespace py = pybind11;
using namespace hydroarc;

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
  d["diverged_at_s"] = r.divergence.time_s;
  d["reason"] = r.divergence.reason;
  return d;
}

py::dict RunDict(const RunResult& r) {
  py::dict d = MetricsDict(r);
  if (!r.trace.empty()) {
    py::dict t;
    t["t_s"] = Column<TraceRow>(r.trace, [](const TraceRow& x) { return x.t; });
    t["qd_rad"] = Column<TraceRow>(r.trace, [](const TraceRow& x) { return x.qd; });
    t["q_rad"] = Column<TraceRow>(r.trace, [](const TraceRow& x) { return x.q; });
    t["q_meas_rad"] = Column<TraceRow>(r.trace, [](const TraceRow& x) { return x.q_meas; });
    t["e_rad"] = Column<TraceRow>(r.trace, [](const TraceRow& x) { return x.e; });
    t["u_V"] = Column<TraceRow>(r.trace, [](const TraceRow& x) { return x.u_V; });
    t["p1_Pa"] = Column<TraceRow>(r.trace, [](const TraceRow& x) { return x.p1; });
    t["p2_Pa"] = Column<TraceRow>(r.trace, [](const TraceRow& x) { return x.p2; });
    // The controller's log channels by the names it declared (ARC: theta1..theta7).
    for (std::size_t i = 0; i < r.channels.size(); ++i)
      t[py::str(r.channels[i])] = Column<TraceRow>(r.trace, [i](const TraceRow& x) { return x.channels[i]; });
    d["trace"] = t;
  }
  return d;
}

std::string TypeName(const py::handle& o) { return py::str(py::type::of(o).attr("__name__")); }

// Python's bool and numpy's: a switch's value, never a number (as a config file's `true`).
bool IsBool(const py::handle& v) {
  // Kept for the process (a static py::object would be released after the interpreter ends).
  static const py::handle numpy_bool = py::object(py::module_::import("numpy").attr("bool_")).release();
  return PyBool_Check(v.ptr()) || py::isinstance(v, numpy_bool);
}

// A controller written in Python: any object with reset(input) and step(input) -> volts.
// Step is noexcept; an exception is kept, the command becomes NaN (the run stops as
// diverged on the next check) and the exception is raised again when the run returns.
class PythonController final : public Controller {
 public:
  PythonController(py::object obj, const std::string& name) : obj_(std::move(obj)) {
    for (const char* m : {"reset", "step"})
      if (!py::hasattr(obj_, m)) throw py::type_error(std::string("a controller needs a method ") + m + "(input)");
    reset_ = obj_.attr("reset");
    step_ = obj_.attr("step");
    who_ = fmt::format("controller '{}' ({})", name, TypeName(obj_));
  }
  void Reset(const ControlInput& first) override {
    if (!error_) Call(reset_, first);
  }
  double Step(const ControlInput& in, ControlLog& log) noexcept override {
    log = {};
    if (error_) return std::numeric_limits<double>::quiet_NaN();
    try {
      log.u_V = Volts(Call(step_, in), in.t);
    } catch (...) {  // a Python exception, or a step that returned no number
      error_ = std::current_exception();
      log.u_V = std::numeric_limits<double>::quiet_NaN();
    }
    return log.u_V;
  }
  void RaiseIfFailed() {
    if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
  }

 private:
  double Volts(const py::object& r, double t) const {
    if (PyFloat_CheckExact(r.ptr())) return PyFloat_AS_DOUBLE(r.ptr());  // the usual case, every sample
    const std::string what = fmt::format("{}: step() at t = {} s returned {}", who_, t, TypeName(r));
    if (IsBool(r) || !(py::isinstance<py::int_>(r) || py::hasattr(r, "__float__")))
      throw py::type_error(what + ", not a number of volts");
    // float() itself, not pybind11's cast, which drops the reason (an int past a double's
    // range, an array of many values, a __float__ that raised): raised again, chained.
    try {
      return py::float_(r).cast<double>();
    } catch (py::error_already_set& e) {
      py::raise_from(e, PyExc_TypeError, (what + " that float() refused: " + e.what()).c_str());
      throw py::error_already_set();
    }
  }
  // A copy: the loop's input lives for one sample, and a controller may keep what it was given.
  py::object Call(const py::object& f, const ControlInput& in) { return f(py::cast(in, py::return_value_policy::copy)); }
  py::object obj_, reset_, step_;
  std::string who_;
  std::exception_ptr error_;
};

// Runs in flight with the GIL released: a plug-in may not be registered meanwhile (the
// registry is read without a lock).
std::atomic<int> g_runs_in_flight{0};
struct InFlight {
  InFlight() { ++g_runs_in_flight; }
  ~InFlight() { --g_runs_in_flight; }
  InFlight(const InFlight&) = delete;
  InFlight& operator=(const InFlight&) = delete;
};

template <class F> auto Checked(F&& f) {  // hydroarc's errors as Python's ValueError
  try {
    return f();
  } catch (const ConfigError& e) {
    throw py::value_error(e.what());
  } catch (const std::invalid_argument& e) {
    throw py::value_error(e.what());
  } catch (const std::out_of_range& e) {
    throw py::value_error(e.what());
  }
}

// A config's field by its dotted key, of any kind (FieldFinder returns only a real number's).
struct Field {
  double* real = nullptr;
  int* integer = nullptr;
  bool* flag = nullptr;
  std::string kind;  // "" for no such key
};
class AnyFieldFinder {
 public:
  explicit AnyFieldFinder(std::string key, std::string prefix = {}) : key_(std::move(key)), prefix_(std::move(prefix)) {}
  template <class T> void section(std::string_view key, T& sub) {
    const std::string path = prefix_ + std::string(key) + ".";
    if (key_.compare(0, path.size(), path) != 0) return;
    AnyFieldFinder inner(key_, path);
    sub.visit(inner);
    if (!inner.field.kind.empty()) field = inner.field;
  }
  void operator()(std::string_view key, double& v, const ParamMeta&) {
    if (Is(key)) field = {&v, nullptr, nullptr, "a real number"};
  }
  void operator()(std::string_view key, int& v, const ParamMeta&) {
    if (Is(key)) field = {nullptr, &v, nullptr, "an integer"};
  }
  void operator()(std::string_view key, bool& v, const ParamMeta&) {
    if (Is(key)) field = {nullptr, nullptr, &v, "a switch (true/false)"};
  }
  void operator()(std::string_view key, std::string&, const ParamMeta&) {
    if (Is(key)) field = {nullptr, nullptr, nullptr, "a string"};
  }
  void operator()(std::string_view key, std::span<double>, const ParamMeta&) {
    if (Is(key)) field = {nullptr, nullptr, nullptr, "an array"};
  }
  Field field;

 private:
  bool Is(std::string_view key) const { return key_ == prefix_ + std::string(key); }
  std::string key_, prefix_;
};

// A real number, an integer or a switch of the config, or KeyError naming the key.
Field FindField(StudyConfig& c, const std::string& key) {
  AnyFieldFinder finder(key);
  c.visit(finder);
  const Field& f = finder.field;
  if (f.kind.empty()) {
    std::string hint;
    if (key.rfind("controllers.", 0) == 0) {
      const std::string table = key.substr(12, key.find('.', 12) - 12);
      if (!c.controllers.Find(table))
        hint = " (no registered controller reads [controllers." + table +
               "]: a plug-in's table exists in a Config made after its load_plugin)";
    }
    throw py::key_error("no key '" + key + "' in the config" + hint);
  }
  if (!f.real && !f.integer && !f.flag)
    throw py::key_error("key '" + key + "' is " + f.kind + ", not a real number, an integer or a switch");
  return f;
}

// Writes `value` into the field as a config file's value of that kind would be read: a
// number for a real key, an integer for an integer key, True/False for a switch.
void SetField(const Field& f, const std::string& key, const py::object& value) {
  const std::string give = fmt::format("set('{}'): the key is {}: give ", key, f.kind), type = TypeName(value);
  if (f.flag) {
    if (!IsBool(value)) throw py::type_error(give + "True or False, not " + type + " (as a config file's 1 is refused)");
    *f.flag = PyObject_IsTrue(value.ptr()) == 1;
    return;
  }
  if (IsBool(value)) throw py::type_error(give + "a number, not " + type + " (as a config file's true is refused)");
  if (f.integer) {
    if (!PyIndex_Check(value.ptr()))
      throw py::type_error(give + "an int, not " + type + " (as a config file's 16.0 is refused for an integer)");
    int overflow = 0;
    const long long i = PyLong_AsLongLongAndOverflow(py::int_(value).ptr(), &overflow);
    if (overflow || i < std::numeric_limits<int>::min() || i > std::numeric_limits<int>::max())
      throw py::value_error(fmt::format("set('{}'): {} is out of an integer's range", key, std::string(py::str(value))));
    *f.integer = static_cast<int>(i);
    return;
  }
  if (!(PyFloat_Check(value.ptr()) || PyLong_Check(value.ptr()) || py::hasattr(value, "__float__")))
    throw py::type_error(give + "a number, not " + type);
  try {
    *f.real = py::float_(value).cast<double>();
  } catch (py::error_already_set& e) {  // an int past a double's range, a __float__ that raised
    py::raise_from(e, PyExc_TypeError, (give + "a number (float() of this " + type + " raised " + e.what() + ")").c_str());
    throw py::error_already_set();
  }
}

py::object GetField(const Field& f) {
  if (f.flag) return py::bool_(*f.flag);
  if (f.integer) return py::int_(*f.integer);
  return py::float_(*f.real);
}

// A config or ranges file named to Python: a directory would read as an empty file, and so
// give the defaults, and a FIFO would block. (A missing file: the parser says so.)
void RequireRegularFile(const std::string& path, const char* what) {
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (path.empty()) throw py::value_error(std::string(what) + ": an empty path");
  if (std::filesystem::is_directory(st)) throw py::value_error(path + ": a directory, not a TOML file");
  if (std::filesystem::exists(st) && !std::filesystem::is_regular_file(st))
    throw py::value_error(path + ": not a regular file");
}

Posture ParsePosture(const std::string& s) {
  if (s == "A" || s == "a") return Posture::A;
  if (s == "B" || s == "b") return Posture::B;
  throw py::value_error("posture '" + s + "' is not A or B");
}

}  // namespace

PYBIND11_MODULE(hydroarc, m) {
  m.doc() = "hydroarc: the emulated hydraulic swing joint of Xia et al. (2022), its controllers and the study";

  py::class_<StudyConfig>(m, "Config", "a study's whole configuration (the defaults, or a TOML file over them)")
      .def(py::init<>())
      .def_static("load",
                  [](const std::string& path) {
                    RequireRegularFile(path, "Config.load");
                    return Checked([&] { return LoadStudyConfig(path); });
                  },
                  py::arg("path"), "the defaults overridden by a TOML file; ValueError names the file, key and reason")
      .def("toml", [](const StudyConfig& c, bool comments) { return ToToml(c, comments); }, py::arg("comments") = true,
           "the effective config as TOML, each value with its unit, meaning and source")
      .def("__str__", [](const StudyConfig& c) { return ToToml(c); })
      .def("get", [](StudyConfig& c, const std::string& key) { return GetField(FindField(c, key)); }, py::arg("key"),
           "a real number, an integer or a switch by its dotted key, e.g. 'plant.valve.natural_frequency_Hz'")
      .def("set",
           [](StudyConfig& c, const std::string& key, const py::object& value) {
             StudyConfig copy = c;
             SetField(FindField(copy, key), key, value);
             Checked([&] { CheckStudyConfig(copy, "set('" + key + "')"); return 0; });
             c = copy;
           },
           py::arg("key"), py::arg("value"),
           "sets a real number, an integer or a switch, checked like a config file (all or nothing; a bool is no "
           "number)")
      .def("identify",
           [](StudyConfig& c) {
             const Seed seed = SeedFromIdentification(c);
             SeedControllers(c.controllers, {seed.theta0});
             py::dict d;
             d["theta0"] = seed.theta0;
             d["refused"] = seed.refused;
             if (seed.identified) {
               d["J_kg_m2"] = seed.identified->ols.J;
               d["Df_N_m_s_rad"] = seed.identified->ols.D;
               d["f_N_m"] = seed.identified->ols.f;
             }
             return d;
           },
           "the excitation run and the fit on this plant, seeding ARC's θ̂(0) as the study does");

  // The same names as in C++ (controller.hpp): inp.t, inp.y.q_rad, ..., inp.ref.q, inp.ref.qd, ...
  py::class_<Measurement>(m, "Measurement", "the sensors' readings")
      .def_readonly("q_rad", &Measurement::q_rad, "measured joint angle, rad")
      .def_readonly("p1_Pa", &Measurement::p1_Pa, "measured head-side pressure, Pa (absolute)")
      .def_readonly("p2_Pa", &Measurement::p2_Pa, "measured rod-side pressure, Pa (absolute)")
      .def_readonly("ps_Pa", &Measurement::ps_Pa, "measured supply pressure, Pa (absolute)");
  py::class_<RefSample>(m, "RefSample", "the reference q_d and its three derivatives")
      .def_readonly("q", &RefSample::q, "q_d, rad")
      .def_readonly("qd", &RefSample::qd, "dq_d/dt, rad/s")
      .def_readonly("qdd", &RefSample::qdd, "rad/s^2")
      .def_readonly("qddd", &RefSample::qddd, "rad/s^3");
  py::class_<ControlInput>(m, "ControlInput", "what a controller gets at each sample (SI units; C++'s names)")
      .def_readonly("t", &ControlInput::t, "s")
      .def_readonly("y", &ControlInput::y, "the measurement (y.q_rad, y.p1_Pa, y.p2_Pa, y.ps_Pa)")
      .def_readonly("ref", &ControlInput::ref, "the reference (ref.q, ref.qd, ref.qdd, ref.qddd)");

  py::class_<VelocityFilter>(m, "VelocityFilter", "the controllers' online differentiator (exact first-order hold)")
      .def(py::init<double, double, double>(), py::arg("wn_rad_s"), py::arg("xi"), py::arg("period_s"))
      .def("reset", &VelocityFilter::Reset, py::arg("q"))
      .def("update", &VelocityFilter::Update, py::arg("q"), "feeds one sample, returns the velocity estimate (rad/s)");

  m.def("controllers", [] {
    py::list l;
    for (const auto& e : Registry()) {
      py::dict d;
      d["name"] = e.name;
      d["label"] = ControllerLabel(e);
      d["description"] = e.description;
      l.append(d);
    }
    return l;
  }, "the registered controllers (built-in and loaded plug-ins)");

  m.def("load_plugin", [](const std::string& path) {
    if (g_runs_in_flight > 0) throw py::value_error("load_plugin: runs are in flight in other threads; load plug-ins first");
    try {
      return LoadPlugin(path);
    } catch (const std::runtime_error& e) {
      throw py::value_error(e.what());
    }
  }, py::arg("path"), "registers a plug-in's controllers; a Config made afterwards has their tables");

  m.def("simulate",
        [](const StudyConfig& c, py::array_t<double, py::array::c_style | py::array::forcecast> volts,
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
          for (const OpenLoopColumn& c : OpenLoopColumns()) d[c.name] = Column<OpenLoopRow>(r.rows, c.get);
          d["diverged"] = r.divergence.diverged;
          d["reason"] = r.divergence.reason;
          return d;
        },
        py::arg("config"), py::arg("volts"), py::arg("posture") = "B", py::arg("initial_angle_rad") = 0.0,
        "open loop: one voltage per sample (zero-order hold); the true and the measured signals as numpy arrays");

  m.def("run",
        [](const StudyConfig& c, int set, py::object controller, bool trace, const std::string& name) {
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
        },
        py::arg("config"), py::arg("set"), py::arg("controller"), py::arg("trace") = false, py::arg("name") = "python",
        "one set (1-4) with a registered controller (by name) or a Python object with reset(input) and "
        "step(input) -> volts; returns the metrics (and the trace's columns as numpy arrays if trace=True)");

  m.def("study",
        [](const StudyConfig& c, std::optional<std::vector<std::string>> names, unsigned threads) {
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
        },
        py::arg("config"), py::arg("controllers") = py::none(), py::arg("threads") = 0,
        "every controller (default: all registered) on Sets 1-4; one metrics dict per run");

  m.def("sweep",
        [](std::size_t plants, std::uint64_t seed, const std::string& out, std::optional<StudyConfig> base,
           std::optional<std::string> ranges, unsigned threads) {
          const StudyConfig b = base ? *base : StudyConfig{};
          if (ranges) RequireRegularFile(*ranges, "sweep(ranges=)");
          {
            InFlight in_flight;
            py::gil_scoped_release release;
            Checked([&] {
              const SweepSpec spec = MakeSweepSpecFromFile(b, ranges.value_or(""), seed, plants);
              return RunSweep(spec, {threads, {}, false}, out);
            });
          }
          const reports::SweepData d = reports::ReadSweep(out);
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
        },
        py::arg("plants"), py::arg("seed") = 1, py::arg("out"), py::arg("base") = py::none(),
        py::arg("ranges") = py::none(), py::arg("threads") = 0,
        "`hydroarc sweep` into OUT (the shipped ranges unless `ranges` names a file); every run's metrics as numpy "
        "arrays");

  m.attr("__version__") = HYDROARC_VERSION;
}
