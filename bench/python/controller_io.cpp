// What a controller sees (the measurement, the reference, the input of a step), the
// controllers' differentiator, the registry and plug-ins.

#include <pybind11/stl.h>

#include "bindings.hpp"
#include "hydroarc/bench/core/plugins.hpp"
#include "hydroarc/bench/core/study_config.hpp"
#include "hydroarc/common/velocity_filter.hpp"
#include "hydroarc/controllers/controller.hpp"
#include "hydroarc/controllers/registry.hpp"
#include "hydroarc/plant/actuator_model.hpp"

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

  // The nominal actuator a controller is told about ([model]: a data sheet and a tape measure),
  // never the plant's truth: what a Python law needs for a valve inverse, as FF-PID and ARC have.
  py::class_<ActuatorModel>(m, "ActuatorModel",
                            "the controllers' nominal actuator, from a config's [model] table (never the plant's truth)")
      .def(py::init([](const StudyConfig& c) { return ActuatorModel::FromModel(c.model); }), py::arg("config"))
      .def_readonly("A1", &ActuatorModel::A1, "head-side area, m^2")
      .def_readonly("A2", &ActuatorModel::A2, "rod-side (annulus) area, m^2")
      .def_readonly("stroke", &ActuatorModel::stroke, "m")
      .def_readonly("kv", &ActuatorModel::kv, "nominal edge flow gain: Q = kv U sqrt(dp), m^3/(s V sqrt(Pa))")
      .def_readonly("ps", &ActuatorModel::ps, "nominal supply pressure, Pa")
      .def_readonly("pr", &ActuatorModel::pr, "nominal return pressure, Pa")
      .def("lever", [](const ActuatorModel& a, double q) { return a.Lever(q); }, py::arg("q"),
           "x'(q) = dx_L/dq, m/rad")
      .def("kinematics", [](const ActuatorModel& a, double q) {
             const ActuatorModel::Kinematics k = a.KinematicsAt(a.AngleAt(q));
             py::dict d;
             d["length_m"] = k.length;
             d["lever_m_rad"] = k.lever;
             d["lever_rate_m_rad2"] = k.lever_rate;
             d["travel_m"] = k.travel;
             d["V1_m3"] = k.V1;
             d["V2_m3"] = k.V2;
             d["stiffness_factor_m"] = a.StiffnessFactor(k);  // A1^2/V1 + A2^2/V2: Q_L = this x' q̇ at steady speed
             return d;
           }, py::arg("q"), "everything that depends on q alone: x_L, x', x'', travel, V1, V2, A1^2/V1 + A2^2/V2")
      .def("valve_flow_gain", [](const ActuatorModel& a, double q, double p1, double p2, double ps, bool positive) {
             return a.ValveFlowGain(a.KinematicsAt(a.AngleAt(q)), p1, p2, ps, positive);
           }, py::arg("q"), py::arg("p1"), py::arg("p2"), py::arg("ps"), py::arg("positive"),
           "the bracket of the paper's (5) and (26): Q_L = U * gain, m^2/(s V), on the branch of the command's sign");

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
