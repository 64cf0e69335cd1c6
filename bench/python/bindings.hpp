#pragma once
// What the files of the `hydroarc` Python module share: one Bind function per topic (the
// config, what a controller sees, the runs), the conversions of hydroarc's errors and of
// Python's values, and the count of runs in flight with the GIL released.

#include <pybind11/pybind11.h>

#include <atomic>
#include <stdexcept>
#include <string>

#include "hydroarc/bench/core/config_io.hpp"  // ConfigError

namespace hydroarc::python {

namespace py = pybind11;

void BindConfig(py::module_& m);            ///< Config (config.cpp)
void BindControllerIo(py::module_& m);      ///< what a controller sees, the registry, plug-ins (controller_io.cpp)
void BindRuns(py::module_& m);              ///< simulate, run, study, sweep (runs.cpp)

std::string TypeName(const py::handle& o);

/// Python's bool and numpy's: a switch's value, never a number (as a config file's `true`).
bool IsBool(const py::handle& v);

/// A config or ranges file named to Python: a directory would read as an empty file, and so
/// give the defaults, and a FIFO would block. (A missing file: the parser says so.)
void RequireRegularFile(const std::string& path, const char* what);

/// Runs in flight with the GIL released: a plug-in may not be registered meanwhile (the
/// registry is read without a lock).
extern std::atomic<int> g_runs_in_flight;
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

}  // namespace hydroarc::python
