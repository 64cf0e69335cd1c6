// Config: the defaults or a TOML file over them, its values by dotted key, its identification.

#include <pybind11/stl.h>

#include <limits>

#include <fmt/format.h>

#include "bindings.hpp"
#include "hydroarc/bench/core/config_io.hpp"
#include "hydroarc/bench/core/identify.hpp"
#include "hydroarc/bench/core/study_config.hpp"

namespace hydroarc::python {

namespace {

// A config's field by its dotted key: a pointer to it if it is a real number, an integer or a
// switch, and what it is ("" for no such key).
struct Field {
  double* real = nullptr;
  int* integer = nullptr;
  bool* flag = nullptr;
  std::string kind;
};

// A real number, an integer or a switch of the config, or KeyError naming the key.
Field FindField(StudyConfig& c, const std::string& key) {
  FieldFinder finder(key);
  c.visit(finder);
  const Field f{finder.number(), finder.integer(), finder.flag(), finder.kind()};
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

}  // namespace

void BindConfig(py::module_& m) {
  py::class_<StudyConfig>(m, "Config",
                          "a study's whole configuration (the defaults: every family's shipped population-tuned gains, "
                          "bench/configs/population_tuned.toml; or a TOML file over them)")
      .def(py::init([] { return DefaultStudyConfig(); }))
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
             ApplySeed(c, seed);
             py::dict d;
             d["theta0"] = seed.theta0;
             d["refused"] = seed.refused;
             if (seed.identified) {
               d["J_kg_m2"] = seed.identified->ols.J;
               d["Df_N_m_s_rad"] = seed.identified->ols.D;
               d["f_N_m"] = seed.identified->ols.f;
               if (seed.identified->valve) d["valve_overlap_fit"] = seed.identified->valve->overlap;  // as fitted
               d["valve_overlap"] = c.model.valve_overlap;  // the inverse's o now (the fit, clamped, where [model] asks)
             }
             return d;
           },
           "the excitation run and the fit on this plant, seeding ARC's θ̂(0) as the study does");
}

}  // namespace hydroarc::python
