"""The Python module: configs, the open loop, a set, a study, a sweep, plug-ins, and a
controller written in Python in the same closed loop as the C++ ones."""
import math
import os
import time

import numpy as np
import pytest

import hydroarc


class PythonPid:
    """The PID of controllers/src/pid.cpp, line for line: U = -Kp (z1 + I/Ti + Td ż1), conditional
    anti-windup, ż1 from the same online differentiator."""

    def __init__(self, config):
        self.kp = config.get("controllers.pid.kp_V_rad")
        self.ti = config.get("controllers.pid.ti_s")
        self.td = config.get("controllers.pid.td_s")
        self.limit = config.get("model.command_limit_V")
        self.period = config.get("plant.sampling.period_s")
        self.filter = hydroarc.VelocityFilter(config.get("controllers.pid.velocity_filter_wn_rad_s"),
                                              config.get("controllers.pid.velocity_filter_xi"), self.period)
        self.integral = 0.0

    def reset(self, first):
        self.integral = 0.0
        self.filter.reset(first.y.q_rad)

    def step(self, inp):
        qdot = self.filter.update(inp.y.q_rad)
        z1 = inp.y.q_rad - inp.ref.q
        u = -(self.kp * (z1 + self.integral / self.ti + self.td * (qdot - inp.ref.qd)))
        saturated, pushes_out = abs(u) >= self.limit, (z1 > 0) == (u < 0)
        if not (saturated and pushes_out):
            self.integral += z1 * self.period
        return u


def test_a_python_pid_gives_the_cpp_pids_metrics():
    config = hydroarc.Config()
    for s in (1, 4):
        cpp = hydroarc.run(config, s, "pid")
        start = time.perf_counter()
        py = hydroarc.run(config, s, PythonPid(config), name="pypid")
        seconds = time.perf_counter() - start
        print(f"set {s}: one Python-controller run in {seconds:.2f} s ({1 / seconds:.2f} runs/s)")
        assert py["controller"] == "pypid" and not py["diverged"]
        for key in ("mu_rad", "max_rad", "sigma_rad", "rms_rad", "mean_e_rad"):
            assert py[key] == cpp[key], key  # the same law in the same loop: the same numbers, bit for bit


def test_a_controller_may_keep_its_inputs():
    """Each input is the controller's own copy: one kept from a sample still holds that sample."""
    class Keeper:
        def reset(self, first):
            self.first, self.kept = first, []

        def step(self, inp):
            self.kept.append(inp)
            return -70.0 * (inp.y.q_rad - inp.ref.q)

    k = Keeper()
    hydroarc.run(hydroarc.Config(), 1, k)
    assert k.first.t == 0.0
    times = [i.t for i in k.kept]
    assert times[0] == 0.0 and all(b > a for a, b in zip(times, times[1:]))


def test_the_controller_matters():
    """The test above would pass if the loop ignored the controller: a weaker Python PID must differ."""
    config = hydroarc.Config()
    weak = hydroarc.Config()
    weak.set("controllers.pid.kp_V_rad", 10.0)
    a = hydroarc.run(config, 2, PythonPid(config))
    b = hydroarc.run(config, 2, PythonPid(weak))
    assert b["mu_rad"] > 1.5 * a["mu_rad"]


def test_a_python_exception_reaches_the_caller():
    class Broken:
        def reset(self, first):
            pass

        def step(self, inp):
            raise ZeroDivisionError("inside step")

    with pytest.raises(ZeroDivisionError, match="inside step"):
        hydroarc.run(hydroarc.Config(), 1, Broken())
    with pytest.raises(TypeError, match="needs a method reset"):
        hydroarc.run(hydroarc.Config(), 1, object())

    class Wrong:
        def __init__(self, value):
            self.value = value

        def reset(self, first):
            pass

        def step(self, inp):
            return self.value

    for value, name in (("1.0", "str"), (None, "NoneType"), (True, "bool")):
        with pytest.raises(TypeError, match=f"step\\(\\) at t = 0 s returned {name}, not a number of volts"):
            hydroarc.run(hydroarc.Config(), 1, Wrong(value))
    class NumpyVolts:  # numpy's numbers are numbers
        def reset(self, first):
            pass

        def step(self, inp):
            return np.float64(-70.0 * (inp.y.q_rad - inp.ref.q))

    assert not hydroarc.run(hydroarc.Config(), 1, NumpyVolts())["diverged"]


def test_config_load_print_get_set(tmp_path):
    config = hydroarc.Config()
    assert "[controllers.arc]" in str(config)
    assert config.get("plant.sampling.period_s") == 1e-3
    path = tmp_path / "c.toml"
    path.write_text("[plant.valve]\nnatural_frequency_Hz = 50.0\n")
    assert hydroarc.Config.load(str(path)).get("plant.valve.natural_frequency_Hz") == 50.0
    path.write_text("[plant.valve]\nnatural_frequency_hz = 50.0\n")
    with pytest.raises(ValueError, match="key 'plant.valve.natural_frequency_hz': unknown key"):
        hydroarc.Config.load(str(path))
    with pytest.raises(ValueError, match="outside the admissible range"):
        config.set("plant.valve.natural_frequency_Hz", -1.0)
    assert config.get("plant.valve.natural_frequency_Hz") != -1.0  # all or nothing
    with pytest.raises(KeyError):
        config.get("plant.nosuch")
    with pytest.raises(ValueError, match="nosuch.toml: cannot open the file"):
        hydroarc.Config.load(str(tmp_path / "nosuch.toml"))


def test_identification_seeds_arc():
    config = hydroarc.Config()
    before = hydroarc.run(config, 4, "arc")
    d = config.identify()
    assert d["refused"] == ""
    assert 0.6 < d["J_kg_m2"] < 1.1 and d["Df_N_m_s_rad"] > 0 and d["f_N_m"] > 0
    assert len(d["theta0"]) == 7
    after = hydroarc.run(config, 4, "arc")
    # the seed is the config's from now on (μ: M can sit where θ̂(0) does not reach it)
    assert after["mu_rad"] != before["mu_rad"]


def test_open_loop_into_numpy():
    config = hydroarc.Config()
    volts = np.full(500, 1.0)
    r = hydroarc.simulate(config, volts, posture="B")
    assert isinstance(r["q_rad"], np.ndarray) and r["q_rad"].shape == (500,)
    assert not r["diverged"]
    assert r["q_rad"][-1] > r["q_rad"][0]  # a positive command raises q
    down = hydroarc.simulate(config, -volts)
    assert down["q_rad"][-1] < down["q_rad"][0]


def test_open_loop_has_the_states_of_the_csv():
    config = hydroarc.Config()  # the rig: ps is a state, the links are flexible
    r = hydroarc.simulate(config, np.full(300, 8.0), posture="B")
    for name in ("ps_Pa", "q_link_rad", "q_link_dot_rad_s", "xv", "xv_dot_1_s", "ps_meas_Pa"):
        assert r[name].shape == (300,), name
    assert r["ps_Pa"].min() < 0.9 * r["ps_Pa"][0]  # a demand beyond the pump draws ps down
    assert np.max(np.abs(r["q_link_rad"] - r["q_rad"])) > 1e-5


def test_study_and_traces():
    config = hydroarc.Config()
    runs = hydroarc.study(config, ["arc", "pid"], threads=2)
    assert [(r["set"], r["controller"]) for r in runs] == [(s, c) for s in (1, 2, 3, 4) for c in ("arc", "pid")]
    one = hydroarc.run(config, 3, "arc", trace=True)
    e = one["trace"]["e_rad"]
    assert np.max(np.abs(e)) == pytest.approx(one["max_rad"], rel=1e-12)
    # ARC's log channels, by the names it declares; PID declares none
    assert one["trace"]["theta5"].shape == e.shape and one["trace"]["theta1"][0] > 0
    assert "theta1" not in hydroarc.run(config, 3, "pid", trace=True)["trace"]
    # every column of a trace file, by its name, as a study's .npy has them
    for name in ("t_s", "qd_rad", "q_rad", "q_meas_rad", "e_rad", "e_true_rad", "u_V", "p1_Pa", "p2_Pa", "ps_Pa",
                 "xv", "q_link_rad", "ff_m2_s", "fb_m2_s"):
        assert one["trace"][name].shape == e.shape, name
    assert one["status"] == "ok" and not one["diverged"]
    assert runs[4]["max_rad"] == one["max_rad"]  # the study's run, the same numbers
    assert {c["name"] for c in hydroarc.controllers()} >= {"arc", "drc", "pid", "ffpid"}
    with pytest.raises(ValueError, match="unknown controller 'nosuch'"):
        hydroarc.run(config, 1, "nosuch")


def test_sweep_metrics_as_arrays(tmp_path):
    r = hydroarc.sweep(plants=2, seed=3, out=str(tmp_path / "sweep"), threads=2)
    n = 2 * 4 * len(hydroarc.controllers())
    assert r["mu_rad"].shape == (n,) and len(r["controller"]) == n
    assert os.path.exists(tmp_path / "sweep" / "summary.csv")
    bad = tmp_path / "bad.toml"
    bad.write_text("[plant.valve.natural_frequency_hz]\ndistribution = \"uniform\"\nmin = 50.0\nmax = 100.0\nsource = \"typo\"\n")
    with pytest.raises(ValueError, match="no such parameter"):
        hydroarc.sweep(plants=2, out=str(tmp_path / "never"), ranges=str(bad))
    assert not os.path.exists(tmp_path / "never" / "runs.csv")


def test_plugins_load_into_the_module():
    with pytest.raises(ValueError, match="no_such.so: cannot be loaded"):
        hydroarc.load_plugin("/nonexistent/no_such.so")
    with pytest.raises(ValueError, match="controller 'pid': the name is already registered"):
        hydroarc.load_plugin(os.environ["HYDROARC_PLUGIN_DUPLICATE"])
    with pytest.raises(KeyError, match="a plug-in's table exists in a Config made after its load_plugin"):
        hydroarc.Config().set("controllers.smc.lambda_1_s", 30.0)
    assert hydroarc.load_plugin(os.environ["HYDROARC_PLUGIN_SMC"]) == ["smc"]
    assert hydroarc.load_plugin(os.environ["HYDROARC_PLUGIN_SMC"]) == ["smc"]  # a second load: nothing new
    config = hydroarc.Config()  # made after the load: it has the plug-in's table
    assert "[controllers.smc]" in str(config)
    r = hydroarc.run(config, 2, "smc")
    assert not r["diverged"] and r["max_rad"] < 0.01


def test_the_nominal_actuator_for_a_valve_inverse():
    # What a Python law may know: the [model] table's actuator, never the plant's truth.
    config = hydroarc.Config()
    model = hydroarc.ActuatorModel(config)
    h = 1e-6
    k = model.kinematics(0.1)
    dl = (model.kinematics(0.1 + h)["length_m"] - model.kinematics(0.1 - h)["length_m"]) / (2 * h)
    assert model.lever(0.1) == pytest.approx(dl, rel=1e-7) and k["lever_m_rad"] == pytest.approx(dl, rel=1e-7)
    assert k["V1_m3"] > 0 and k["V2_m3"] > 0 and model.A1 > model.A2 > 0
    config.set("model.bore_m", 2 * config.get("model.bore_m"))
    assert hydroarc.ActuatorModel(config).A1 == pytest.approx(4 * model.A1)  # the model table, not the plant
    # A velocity command through the valve inverse (the flow of the paper's (7) at steady speed,
    # Q_L = (A1^2/V1 + A2^2/V2) x' q̇, and u = Q_L / gain), as FF-PID's feedforward.
    class VelocityThroughTheValveInverse:
        def reset(self, first):
            pass

        def step(self, inp):
            y, q = inp.y, inp.y.q_rad
            qdot = inp.ref.qd - 30.0 * (q - inp.ref.q)
            k = model.kinematics(q)
            gain = model.valve_flow_gain(q, y.p1_Pa, y.p2_Pa, y.ps_Pa, qdot >= 0)
            return k["stiffness_factor_m"] * k["lever_m_rad"] * qdot / gain if gain > 0 else 0.0
    r = hydroarc.run(hydroarc.Config(), 1, VelocityThroughTheValveInverse())
    assert r["status"] == "ok" and r["max_rad"] < 5e-3, r  # 2.5e-3 measured (before the inverse was on by default); the wrong inverse (x' q̇ alone) gives 3e-2


def test_the_default_config_holds_the_shipped_population_tuned_gains():
    """hydroarc.Config() is what every program runs without --config: the gains of
    bench/configs/population_tuned.toml, not the one-plant ones of the structs."""
    here = os.path.dirname(os.path.abspath(__file__))
    configs = os.path.join(here, "..", "..", "bench", "configs")
    tuned = hydroarc.Config.load(os.path.join(configs, "population_tuned.toml"))
    one_plant = hydroarc.Config.load(os.path.join(configs, "one_plant.toml"))
    default = hydroarc.Config()
    assert default.toml(False) == tuned.toml(False)
    for key in ("controllers.arc.k1", "controllers.pid.kp_V_rad", "controllers.ffpid.ti_s"):
        assert default.get(key) == tuned.get(key) != one_plant.get(key), key
    assert one_plant.get("controllers.arc.k1") == 160.0
