"""Hostile input to the module (issue 21): every refusal names what it refuses and why, and
nothing is taken silently as something else."""
import os
import re
import shutil
import struct

import numpy as np
import pytest

import hydroarc

REAL_KEY = "plant.valve.natural_frequency_Hz"


def test_a_bool_is_no_number_as_in_a_file(tmp_path):
    """A file's `= true` for a real key is refused: so is set(key, True), numpy's bool too."""
    path = tmp_path / "c.toml"
    path.write_text("[plant.valve]\nnatural_frequency_Hz = true\n")
    with pytest.raises(ValueError, match="expected a number"):
        hydroarc.Config.load(str(path))
    config = hydroarc.Config()
    before = config.get(REAL_KEY)
    for value in (True, False, np.bool_(True)):
        with pytest.raises(TypeError, match=re.escape(f"set('{REAL_KEY}'): the key is a real number: give a number, "
                                                      f"not {type(value).__name__}")):
            config.set(REAL_KEY, value)
    assert config.get(REAL_KEY) == before
    config.set(REAL_KEY, np.float64(60.0))  # numbers still are
    assert config.get(REAL_KEY) == 60.0
    config.set(REAL_KEY, 70)
    assert config.get(REAL_KEY) == 70.0


def _key_of_kind(config, kind):
    """The first key of the config's TOML whose value is a bool ('bool') or an integer ('int')."""
    section = ""
    for line in config.toml(comments=False).splitlines():
        if line.startswith("["):
            section = line.strip("[] ")
        elif "=" in line:
            name, value = (s.strip() for s in line.split("=", 1))
            if (kind == "bool" and value in ("true", "false")) or (kind == "int" and re.fullmatch(r"-?\d+", value)):
                return f"{section}.{name}", value
    raise AssertionError(f"no {kind} key in the config")


def test_switches_take_bools_and_integers_take_ints():
    config = hydroarc.Config()
    switch, text = _key_of_kind(config, "bool")
    assert config.get(switch) is (text == "true")
    config.set(switch, text != "true")
    assert config.get(switch) is (text != "true")
    config.set(switch, np.bool_(text == "true"))
    assert config.get(switch) is (text == "true")
    with pytest.raises(TypeError, match=re.escape(f"set('{switch}'): the key is a switch (true/false): give True or "
                                                  "False, not int")):
        config.set(switch, 1)
    integer, text = _key_of_kind(config, "int")
    assert config.get(integer) == int(text)
    for value in (True, np.bool_(False)):
        with pytest.raises(TypeError, match="the key is an integer: give a number, not bool"):
            config.set(integer, value)
    with pytest.raises(TypeError, match="the key is an integer: give an int, not float"):
        config.set(integer, float(text))
    with pytest.raises(ValueError, match="is out of an integer's range"):
        config.set(integer, 2**40)
    config.set(integer, np.int64(int(text)))
    assert config.get(integer) == int(text)


def test_config_load_refuses_a_directory(tmp_path):
    with pytest.raises(ValueError, match=re.escape(f"{tmp_path}: a directory, not a TOML file")):
        hydroarc.Config.load(str(tmp_path))
    with pytest.raises(ValueError, match="nosuch.toml: cannot open the file"):
        hydroarc.Config.load(str(tmp_path / "nosuch.toml"))
    with pytest.raises(ValueError, match=re.escape(f"{tmp_path}: a directory, not a TOML file")):
        hydroarc.sweep(plants=1, out=str(tmp_path / "never"), ranges=str(tmp_path))
    assert not os.path.exists(tmp_path / "never")


class Volts:
    """Good volts until t reaches `at`, then `value`."""

    def __init__(self, value, at=0.0):
        self.value, self.at, self.bad_t = value, at, None

    def reset(self, first):
        pass

    def step(self, inp):
        if inp.t >= self.at:
            self.bad_t = inp.t
            return self.value
        return -70.0 * (inp.y.q_rad - inp.ref.q)


class RaisingFloat:
    def __float__(self):
        raise RuntimeError("no volts today")


@pytest.mark.parametrize("value, cause, reason", [
    (10**400, OverflowError, "int too large to convert to float"),
    (np.array([1.0, 2.0]), TypeError, "arrays can be converted"),
    (RaisingFloat(), RuntimeError, "no volts today"),
], ids=["an int past a double", "an array of two", "a __float__ that raises"])
def test_a_step_that_returns_no_volts_names_the_time_and_keeps_the_cause(value, cause, reason):
    """A bare "Unable to cast Python instance to C++ type" named neither the time nor the
    controller, and the reason was lost: the error names both and chains the original."""
    ctrl = Volts(value, at=0.25)
    with pytest.raises(TypeError) as e:
        hydroarc.run(hydroarc.Config(), 1, ctrl, name="mine")
    assert ctrl.bad_t >= 0.25
    assert f"controller 'mine' (Volts): step() at t = {ctrl.bad_t} s returned {type(value).__name__}" in str(e.value)
    assert reason in str(e.value)
    assert isinstance(e.value.__cause__, cause) and reason in str(e.value.__cause__)


def test_velocity_filter_refuses_what_gives_nan():
    with pytest.raises(ValueError, match="period_s = 0 must be a positive finite number"):
        hydroarc.VelocityFilter(300, 0.707, 0.0)
    with pytest.raises(ValueError, match="wn_rad_s = -300 must be a positive finite number"):
        hydroarc.VelocityFilter(-300, 0.707, 1e-3)
    with pytest.raises(ValueError, match="xi = 0 must be a positive finite number"):
        hydroarc.VelocityFilter(300, 0.0, 1e-3)
    with pytest.raises(ValueError, match="xi = nan"):
        hydroarc.VelocityFilter(300, float("nan"), 1e-3)
    f = hydroarc.VelocityFilter(300, 0.707, 1e-3)
    f.reset(0.0)
    assert np.isfinite(f.update(1e-3))


def _loaded_image_size(path):
    """Where the last PT_LOAD segment of a 64-bit little-endian ELF file ends, from its program headers."""
    with open(path, "rb") as f:
        data = f.read(1 << 16)
    phoff, = struct.unpack_from("<Q", data, 0x20)
    phentsize, phnum = struct.unpack_from("<HH", data, 0x36)
    end = 0
    for i in range(phnum):
        p_type, = struct.unpack_from("<I", data, phoff + i * phentsize)
        p_offset, = struct.unpack_from("<Q", data, phoff + i * phentsize + 0x08)
        p_filesz, = struct.unpack_from("<Q", data, phoff + i * phentsize + 0x20)
        if p_type == 1:  # PT_LOAD
            end = max(end, p_offset + p_filesz)
    return end


def test_plugins_that_are_not_whole_are_refused_before_loading(tmp_path):
    """A truncated copy of a real plug-in killed the interpreter with SIGBUS inside dlopen."""
    whole = os.environ["HYDROARC_PLUGIN_SMC"]
    # Half the file (past the segments in a Debug build: the section headers lost) and half the
    # loaded image (in the middle of a segment).
    for name, size, reason in (("file", os.path.getsize(whole) // 2, r"truncated: "),
                               ("image", _loaded_image_size(whole) // 2, r"truncated: segment \d+ ends at byte \d+, "
                                                                         rf"the file has {_loaded_image_size(whole) // 2} bytes\)")):
        half = tmp_path / f"libhalf_{name}.so"
        shutil.copyfile(whole, half)
        os.truncate(half, size)
        with pytest.raises(ValueError, match=re.escape(f"plug-in {half}: cannot be loaded (") + reason):
            hydroarc.load_plugin(str(half))
    header = tmp_path / "libheader.so"  # only the ELF header: no program header inside the file
    with open(whole, "rb") as src:
        header.write_bytes(src.read(64))
    with pytest.raises(ValueError, match="cannot be loaded \\(truncated: its program headers end past its 64 bytes"):
        hydroarc.load_plugin(str(header))
    text = tmp_path / "libtext.so"
    text.write_text("INPUT(libc.so.6)\n")
    with pytest.raises(ValueError, match=re.escape(f"plug-in {text}: cannot be loaded (not an ELF file)")):
        hydroarc.load_plugin(str(text))
    with pytest.raises(ValueError, match=re.escape(f"plug-in {tmp_path}: cannot be loaded (not a regular file)")):
        hydroarc.load_plugin(str(tmp_path))


def test_a_null_info_is_refused_naming_the_path():
    path = os.environ["HYDROARC_PLUGIN_NULL_INFO"]
    with pytest.raises(ValueError, match=re.escape(f"plug-in {path}: its hydroarc_plugin_info returned a null version")):
        hydroarc.load_plugin(path)
