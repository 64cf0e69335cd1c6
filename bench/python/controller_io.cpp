// What a controller sees (the measurement, the reference, the input of a step), the
// controllers' differentiator, the registry and plug-ins.

#include <pybind11/stl.h>

#include "bindings.hpp"
#include "hydroarc/bench/core/plugins.hpp"
#include "hydroarc/common/velocity_filter.hpp"
#include "hydroarc/controllers/controller.hpp"
#include "hydroarc/controllers/registry.hpp"

namespace hydroarc::python {

void BindControllerIo(py::module_& m) {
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
  }, py::arg("path"),
     "registers a plug-in's controllers and plant effects; returns their names ('plant.KEY' for an effect); a Config "
     "made afterwards has their tables");
}

}  // namespace hydroarc::python
