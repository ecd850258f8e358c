"""The Python module plumb against the plumb command line (docs/python.md).

Run by ctest (python_module) with PYTHONPATH at the built module and
PLUMB_EXE the built plumb tool: the module's columns must be the ones
`plumb angles` / `plumb correct --digits 12` write, value for value to 1e-9
deg (NaN where the tool writes an empty field), its errors the tool's
messages, its flags the tool's words.
"""
import csv
import json
import math
import os
import subprocess
import sys
import threading
import time
import tracemalloc

import numpy as np
import pytest

import plumb

PLUMB = os.environ["PLUMB_EXE"]
TRIADS = ["gx", "gy", "gz", "bx", "by", "bz"]


def run_plumb(*args, check=True):
    p = subprocess.run([PLUMB, *map(str, args)], capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError(f"plumb {' '.join(map(str, args))}: exit {p.returncode}: {p.stderr}")
    return p


def read_csv(path):
    """The header and the rows of a plumb CSV, '#' lines skipped."""
    with open(path, newline="") as f:
        lines = [line for line in f if not line.startswith("#") and line.strip()]
    rows = list(csv.reader(lines))
    return rows[0], rows[1:]


def triads(path):
    header, rows = read_csv(path)
    cols = [header.index(c) for c in TRIADS]
    a = np.array([[float(r[c]) for c in cols] for r in rows])
    return np.ascontiguousarray(a[:, :3]), np.ascontiguousarray(a[:, 3:])


@pytest.fixture(scope="session")
def demo(tmp_path_factory):
    """plumb demo's files, and a log of awkward rows beside its check file."""
    d = tmp_path_factory.mktemp("demo")
    run_plumb("demo", "-o", d)
    # Rows the tool writes empty fields for: vertical (no toolface), a field
    # along gravity (no azimuth), beyond the stand's reach, no field at all.
    edge = d / "edge.csv"
    edge.write_text(
        "gx,gy,gz,bx,by,bz\n"
        "0,0,9.81,15000,0,47000\n"
        "0.001,0.002,9.81,0,0,50000\n"
        "8.5,1.2,4.9,16000,3000,46000\n"
        "0.02,-0.03,9.8,0,0,0\n"
        "-0.3,0.4,9.7,-12000,9000,47000\n"
    )
    return d


def cli_columns(table, log, *options, command="correct"):
    """The columns the tool adds to `log`, by name: floats (NaN for an empty
    field) and the flags' words."""
    out = log.parent / f"{log.stem}_{command}_{len(options)}.csv"
    args = [command] + ([table] if command == "correct" else []) + [log, "--digits", 12, *options, "-o", out]
    run_plumb(*args)
    in_header, _ = read_csv(log)
    header, rows = read_csv(out)
    added = header[len(in_header):]
    cols = {}
    for k, name in enumerate(added, start=len(in_header)):
        if name == "flags":
            cols[name] = [r[k] for r in rows]
        else:
            cols[name] = np.array([float(r[k]) if r[k] != "" else math.nan for r in rows])
    return added, cols


def assert_same_columns(module, added, cli, flags_none):
    assert list(module) == added  # the same columns in the same order
    for name, values in module.items():
        if name == "flags":
            assert values.dtype == np.uint32
            words = ["|".join(plumb.flag_names(int(v))) or flags_none for v in values]
            assert words == cli[name]
            continue
        assert values.dtype == np.float64
        want = cli[name]
        assert np.array_equal(np.isnan(values), np.isnan(want)), name
        ok = ~np.isnan(want)
        diff = np.abs(values[ok] - want[ok])
        if name.endswith("_deg") and "inc" not in name and "dip" not in name and "sd" not in name:
            diff = np.minimum(diff, 360 - diff)  # a toolface that rounds to 360 is written 0
        tol = 1e-9 if name.endswith("_deg") else 1e-8 * np.abs(want[ok]).max()  # |G|, |B|: 9 significant digits
        assert diff.max(initial=0) <= tol, f"{name}: {diff.max()}"


@pytest.mark.parametrize("log", ["check.csv", "edge.csv"])
@pytest.mark.parametrize("method", [None, "spline", "triangulation", "linear", "model"])
def test_correct_equals_the_command_line(demo, log, method):
    table = plumb.load_table(str(demo / "table.json"))
    g, b = triads(demo / log)
    options = ["--method", method] if method else []
    added, cli = cli_columns(demo / "table.json", demo / log, *options)
    result = plumb.correct(table, g, b, method=method)
    assert_same_columns(result, added, cli, "")
    assert len(result["inc_deg"]) == len(g)


def test_correct_uncertainties_equal_the_command_line(demo):
    table = plumb.load_table(str(demo / "table.json"))
    g, b = triads(demo / "check.csv")
    added, cli = cli_columns(demo / "table.json", demo / "check.csv", "--noise", demo / "noise.json")
    assert_same_columns(plumb.correct(table, g, b, noise=plumb.load_noise(str(demo / "noise.json"))), added, cli, "")
    added, cli = cli_columns(demo / "table.json", demo / "check.csv", "--noise", demo / "noise.json", "--row-samples",
                             "7", "--method", "linear")
    noise = plumb.load_noise(str(demo / "noise.json"))
    assert_same_columns(plumb.correct(table, g, b, noise=noise, row_samples=7, method="linear"), added, cli, "")
    added, cli = cli_columns(demo / "table.json", demo / "check.csv", "--sigma", "2e-4,3e-4,1e-4", "--mag-sigma",
                             "1e-4,1e-4,2e-4", "--tf-switch", "3")
    result = plumb.correct(table, g, b, sigma=(2e-4, 3e-4, 1e-4), mag_sigma=(1e-4, 1e-4, 2e-4), tf_switch_deg=3)
    assert_same_columns(result, added, cli, "")
    assert "tf_corr_sd_deg" in result


@pytest.mark.parametrize("log", ["check.csv", "edge.csv"])
def test_angles_equal_the_command_line(demo, log):
    g, b = triads(demo / log)
    added, cli = cli_columns(None, demo / log, command="angles")
    assert_same_columns(plumb.angles(g, b), added, cli, "ok")
    added, cli = cli_columns(None, demo / log, "--tf-switch", "0.5", command="angles")
    assert_same_columns(plumb.angles(g, b, tf_switch_deg=0.5), added, cli, "ok")


def test_angles_without_magnetometer(demo):
    g, _ = triads(demo / "check.csv")
    r = plumb.angles(g)
    assert np.isnan(r["azi_deg"]).all() and np.isnan(r["btotal"]).all()
    assert all("no_magnetic" in plumb.flag_names(int(f)) for f in r["flags"])


def test_flag_names():
    assert plumb.flag_names(0) == []
    assert plumb.flag_names(1 | 64) == ["corrected", "no_magnetic"]
    assert plumb.flag_names(2048 | 4) == ["passed_through", "beyond_stand"]
    assert plumb.FLAGS["dead_zone"] == 8 and plumb.FLAGS["vertical"] == 32
    for word, bit in plumb.FLAGS.items():
        assert plumb.flag_names(bit) == [word]
    with pytest.raises(ValueError, match="no flag's"):
        plumb.flag_names(1 << 20)


def cli_error(*args):
    """The message of the tool's one error line, without 'plumb: error: '."""
    p = run_plumb(*args, check=False)
    assert p.returncode == 1 and p.stderr.startswith("plumb: error: "), p.stderr
    return p.stderr.strip().removeprefix("plumb: error: ")


def test_errors_carry_plumbs_messages(demo, tmp_path):
    text = (demo / "table.json").read_text()
    bad = tmp_path / "bad_table.json"
    bad.write_text(text.replace('"reference_inc_deg"', '"reference_inc_degX"', 1))
    with pytest.raises(ValueError) as e:
        plumb.load_table(str(bad))
    assert str(e.value) == cli_error("correct", bad, demo / "check.csv", "-o", tmp_path / "x.csv")
    edited = tmp_path / "edited.json"
    edited.write_text(text.replace('"id": "virtual plumb-default"', '"id": "edited"', 1))
    with pytest.raises(ValueError) as e:
        plumb.load_table(str(edited))
    assert str(e.value) == cli_error("correct", edited, demo / "check.csv", "-o", tmp_path / "x.csv")
    with pytest.warns(UserWarning, match="the table was edited since plumb wrote it"):
        assert plumb.load_table(str(edited), accept_edited=True).sensor_id == "edited"
    noise = tmp_path / "noise.json"
    noise.write_text("{\n  \"schema\": \"plumb.noise\"\n}\n")
    with pytest.raises(ValueError) as e:
        plumb.load_noise(str(noise))
    assert str(e.value) == cli_error("model", "--noise", noise)
    with pytest.raises(FileNotFoundError):
        plumb.load_table(str(tmp_path / "missing.json"))
    with pytest.raises(IsADirectoryError):
        plumb.load_noise(str(tmp_path))
    table = plumb.load_table(str(demo / "table.json"))
    with pytest.raises(OSError, match="missing_dir"):
        plumb.save_table(table, str(tmp_path / "missing_dir" / "t.json"))
    with pytest.raises(ValueError, match="bogus"):
        plumb.correct(table, [[0.1, 0.1, 9.8]], method="bogus")
    with pytest.raises(ValueError, match="max_inc_deg"):
        plumb.correct(table, [[0.1, 0.1, 9.8]], max_inc_deg=-1.0)


def test_bad_readings_name_their_row(demo):
    table = plumb.load_table(str(demo / "table.json"))
    g = np.array([[0.1, 0.2, 9.8], [0.0, 0.0, 0.0], [0.1, 0.2, 9.8]])
    with pytest.raises(ValueError, match=r"^g\[1\]: gravity reading \(0, 0, 0\) has zero length: no direction$"):
        plumb.correct(table, g)
    g[1] = [0.1, math.nan, 9.8]
    with pytest.raises(ValueError, match=r"^g\[1\]: gravity reading \(0.1, nan, 9.8\) is not finite$"):
        plumb.angles(g)
    g[1] = [1.5e308, 1.5e308, 1.5e308]
    with pytest.raises(ValueError, match=r"^g\[1\]: .*magnitude overflows"):
        plumb.angles(g)
    g[1] = [0.1, 0.2, 9.8]
    b = np.full((3, 3), 1.0)
    b[2, 0] = math.inf
    with pytest.raises(ValueError, match=r"^b\[2\]: magnetometer reading \(inf, 1, 1\) is not finite$"):
        plumb.angles(g, b)
    with pytest.raises(ValueError, match="2 rows, but g has 3"):
        plumb.angles(g, b[:2])
    with pytest.raises(ValueError, match=r"expected an \(N, 3\) array, got shape \(3\)"):
        plumb.angles(g[:, 0])
    with pytest.raises(TypeError):
        plumb.angles("not numbers")


def test_table_and_noise_files(demo, tmp_path):
    table = plumb.load_table(str(demo / "table.json"))
    doc = json.loads((demo / "table.json").read_text())
    assert table.reference_inc_deg == doc["rows"][-1]["inc_deg"]
    assert table.row_inc_deg == [r["inc_deg"] for r in doc["rows"]]
    assert table.default_method == doc["default_method"]["method"]
    assert table.has_model
    plumb.save_table(table, str(tmp_path / "t.json"))
    assert (tmp_path / "t.json").read_text() == (demo / "table.json").read_text()  # what plumb wrote, byte for byte
    noise = plumb.load_noise(str(demo / "noise.json"))
    ndoc = json.loads((demo / "noise.json").read_text())
    assert noise.accel_sigma == [a["sigma"] for a in ndoc["accelerometer"]["axes"]]
    assert noise.average == ndoc["average"]
    plumb.save_noise(noise, str(tmp_path / "n.json"))
    assert (tmp_path / "n.json").read_text() == (demo / "noise.json").read_text()


def test_any_layout_gives_the_same_values(demo):
    table = plumb.load_table(str(demo / "table.json"))
    g, b = triads(demo / "check.csv")
    want = plumb.correct(table, g, b)
    wide = np.zeros((len(g), 7))
    wide[:, 1:4], wide[:, 4:7] = g, b
    strided = np.asfortranarray(g)[::-1][::-1]  # not C-contiguous
    assert not wide[:, 1:4].flags.c_contiguous and not strided.flags.c_contiguous
    for gg, bb in [(wide[:, 1:4], wide[:, 4:7]), (strided, np.asfortranarray(b)), (g.tolist(), b.tolist())]:
        got = plumb.correct(table, gg, bb)
        for k in want:
            np.testing.assert_array_equal(got[k], want[k])
    r = plumb.angles(np.array([[0, 0, 9]], dtype=np.int32))  # converted once
    assert r["inc_deg"][0] == 0 and r["gtotal"][0] == 9


def traced_peak_beyond_outputs(f, *args):
    """The peak of NumPy's traced allocations during f(*args) beyond its
    result arrays: the arrays the call made besides what it returns."""
    tracemalloc.start()
    try:
        tracemalloc.reset_peak()
        base = tracemalloc.get_traced_memory()[0]
        result = f(*args)
        peak = tracemalloc.get_traced_memory()[1] - base
    finally:
        tracemalloc.stop()
    return peak - sum(v.nbytes for v in result.values())


def test_float64_input_is_not_copied():
    n = 400_000
    rng = np.random.default_rng(1)
    g = rng.normal(size=(n, 3)) + [0, 0, 5]
    b = rng.normal(size=(n, 3))
    input_bytes = g.nbytes + b.nbytes
    assert traced_peak_beyond_outputs(plumb.angles, g, b) < input_bytes / 20
    wide = np.zeros((n, 6))
    wide[:, :3], wide[:, 3:] = g, b
    assert traced_peak_beyond_outputs(plumb.angles, wide[:, :3], wide[:, 3:]) < input_bytes / 20  # strided: in place
    # The measure sees a copy: float32 input is converted.
    assert traced_peak_beyond_outputs(plumb.angles, g.astype(np.float32), b.astype(np.float32)) > input_bytes * 0.9


def test_the_kernel_releases_the_gil(demo):
    table = plumb.load_table(str(demo / "table.json"))
    g, b = triads(demo / "check.csv")
    reps = max(1, 600_000 // len(g))
    g, b = np.tile(g, (reps, 1)), np.tile(b, (reps, 1))
    ticks = []
    stop = threading.Event()

    def tick():
        while not stop.is_set():
            ticks.append(time.perf_counter())

    t = threading.Thread(target=tick)
    t.start()
    try:
        time.sleep(0.05)
        start = time.perf_counter()
        plumb.correct(table, g, b)
        end = time.perf_counter()
    finally:
        stop.set()
        t.join()
    inside = [x for x in ticks if start + 0.25 * (end - start) < x < end - 0.25 * (end - start)]
    assert end - start > 0.05, "too short a call to tell"
    assert len(inside) > 100, f"{len(inside)} ticks of the other thread in the middle half of the call"


def without_source(doc):
    """A table document less what names or digests its source."""
    for key in ("source_file", "source_sha256", "content_sha256"):
        doc["made"].pop(key)
    return doc


@pytest.mark.parametrize("limits", [False, True])
def test_calibrate_equals_the_command_line(demo, tmp_path, limits):
    options = ["--sigma", "1e-3,1.2e-3,0.9e-3", "--inc-accuracy", "0.15"] if limits else []
    run_plumb("calibrate", demo / "stand.csv", "-o", tmp_path / "t.json", "--sensor-id", "S1", *options)
    want = json.loads((tmp_path / "t.json").read_text())
    kwargs = dict(sigma=(1e-3, 1.2e-3, 0.9e-3), inc_accuracy_deg=0.15) if limits else {}
    table = plumb.calibrate(**plumb.load_stand(str(demo / "stand.csv")), sensor_id="S1", **kwargs)
    got = json.loads(table.to_json())
    assert ("limits" in got) == limits
    assert without_source(got) == without_source(want)
    assert table.file == "positions"


def test_calibrate_refuses_with_plumbs_message(demo):
    stand = plumb.load_stand(str(demo / "stand.csv"))
    keep = stand["tilt"] == stand["tilt"].max()  # the reference tilt alone
    with pytest.raises(ValueError, match=r"^positions: the stand file has 1 tilt\(s\)"):
        plumb.calibrate(stand["tilt"][keep], stand["roll"][keep], stand["g"][keep])
    stand["g"][3] = [0, 0, 9.81]
    with pytest.raises(ValueError, match=r"^positions:4: station 'T0R03': the reading is exactly vertical"):
        plumb.calibrate(**stand)
    with pytest.raises(ValueError, match="sigma and inc_accuracy_deg go together"):
        plumb.calibrate(**plumb.load_stand(str(demo / "stand.csv")), sigma=(1e-3, 1e-3, 1e-3))


@pytest.mark.parametrize("options", [[], ["--method", "spline,model"], ["--noise", "noise.json"],
                                     ["--sigma", "2e-4,2e-4,2e-4", "--mag-sigma", "1e-4,1e-4,1e-4"]])
def test_evaluate_equals_the_command_line(demo, options):
    options = [str(demo / o) if o == "noise.json" else o for o in options]
    want = json.loads(run_plumb("evaluate", demo / "table.json", demo / "check.csv", "--json", *options).stdout)
    kwargs = {}
    if "--method" in options:
        kwargs["methods"] = options[1].split(",")
    if "--noise" in options:
        kwargs["noise"] = plumb.load_noise(options[1])
    if "--sigma" in options:
        kwargs["sigma"], kwargs["mag_sigma"] = (2e-4,) * 3, (1e-4,) * 3
    got = plumb.evaluate(plumb.load_table(str(demo / "table.json")), **plumb.load_check(str(demo / "check.csv")),
                         **kwargs)
    assert got.pop("check") == "positions" and want.pop("check") == str(demo / "check.csv")
    assert got == want


def test_load_stand_and_check_read_the_files(demo):
    header, rows = read_csv(demo / "stand.csv")
    stand = plumb.load_stand(str(demo / "stand.csv"))
    col = {c: header.index(c) for c in ["station", "tilt", "roll", "gx", "gy", "gz"]}
    first = [r for r in rows if r[col["station"]] == stand["station"][0]]
    assert stand["samples"][0] == len(first)
    mean = np.mean([[float(r[col[c]]) for c in ("gx", "gy", "gz")] for r in first], axis=0)
    np.testing.assert_allclose(stand["g"][0], mean, rtol=1e-12)
    assert stand["tilt"][0] == int(first[0][col["tilt"]]) and stand["roll"][0] == int(first[0][col["roll"]])
    check = plumb.load_check(str(demo / "check.csv"))
    header, rows = read_csv(demo / "check.csv")
    stations = list(dict.fromkeys(r[header.index("station")] for r in rows))
    assert check["station"] == stations
    assert len(check["g"]) == len(stations) and check["b"].shape == (len(stations), 3)
    assert check["row_step_s"] == pytest.approx(0.016)
    assert check["g_clean"].shape == check["g"].shape  # a simulated check file has them
    bad = demo / "stand_without_roll.csv"
    bad.write_text("station,tilt,gx,gy,gz\nA,0,0.1,0.2,9.8\n")
    with pytest.raises(ValueError) as e:
        plumb.load_stand(str(bad))
    assert str(e.value) == cli_error("calibrate", bad, "-o", demo / "never.json")


def test_the_example_corrects_a_log(demo, tmp_path):
    example = os.path.join(os.path.dirname(__file__), "..", "..", "examples", "python", "correct_log.py")
    p = subprocess.run([sys.executable, example, str(demo / "table.json"), str(demo / "check.csv"),
                        str(tmp_path / "plot.png")], capture_output=True, text=True, env=os.environ)
    assert p.returncode == 0, p.stderr
    _, rows = read_csv(demo / "check.csv")
    assert f"{len(rows)} rows corrected" in p.stdout
    try:
        import matplotlib  # noqa: F401
        assert (tmp_path / "plot.png").stat().st_size > 0
    except ImportError:
        assert "matplotlib is not installed" in p.stdout and not (tmp_path / "plot.png").exists()


DISTOX = os.path.join(os.path.dirname(__file__), "..", "data", "real", "distox", "sexytopo_set1.csv")
DISTOX_AXES = "gx=gy,gy=gz,gz=gx,bx=my,by=mz,bz=mx"


def test_base_equals_the_command_line(tmp_path):
    run_plumb("base", DISTOX, "-o", tmp_path / "base.json", "--axes", DISTOX_AXES, "--model", "linear")
    want = json.loads((tmp_path / "base.json").read_text())
    shots = plumb.load_shots(DISTOX, axes=DISTOX_AXES)
    fitted = plumb.base(**shots, model="linear")
    got = json.loads(fitted.to_json())
    for doc in (want, got):  # all but what names the source: the file and its digest, the shots' lines in it
        doc.pop("source"), doc.pop("source_sha256")
        for shot in doc["quality"]["shots"]:
            shot.pop("line")
    assert got == want
    plumb.save_base(fitted, str(tmp_path / "mine.json"))
    loaded = plumb.load_base(str(tmp_path / "mine.json"))
    assert loaded.model == "linear" and loaded.axes == shots["axes"] and loaded.dip_deg == fitted.dip_deg
    with pytest.raises(ValueError, match="has no fit to write"):
        loaded.to_json()
    with pytest.raises(ValueError, match=r"^model: 'bogus' is not one of"):
        plumb.base(**shots, model="bogus")
    with pytest.raises(ValueError, match=r"^shots: "):
        plumb.base(shots["g"][:5], shots["b"][:5])


def test_angles_and_correct_with_a_base_equal_the_command_line(demo, tmp_path):
    run_plumb("base", DISTOX, "-o", tmp_path / "base.json", "--axes", DISTOX_AXES)
    base = plumb.load_base(str(tmp_path / "base.json"))
    shots = plumb.load_shots(DISTOX, axes=DISTOX_AXES)  # the shots as a log, in the base's frame
    raw = tmp_path / "raw.csv"
    raw.write_text(open(DISTOX).read())
    added, cli = cli_columns(None, raw, "--base", tmp_path / "base.json", "--axes", DISTOX_AXES, command="angles")
    assert_same_columns(plumb.angles(shots["g"], shots["b"], base=base), added, cli, "ok")
    table = plumb.load_table(str(demo / "table.json"))
    added, cli = cli_columns(demo / "table.json", raw, "--base", tmp_path / "base.json", "--axes", DISTOX_AXES)
    assert_same_columns(plumb.correct(table, shots["g"], shots["b"], base=base), added, cli, "")
    assert not np.array_equal(plumb.angles(shots["g"], shots["b"])["inc_deg"],
                              plumb.angles(shots["g"], shots["b"], base=base)["inc_deg"])


def test_a_table_built_on_a_base_equals_the_command_line(demo, tmp_path):
    """calibrate(base=) as plumb calibrate --base; correct and evaluate apply the table's base untold."""
    for args in (["simulate", "tumble", "--seed", "1", "-o", tmp_path / "shots.csv"],
                 ["base", tmp_path / "shots.csv", "-o", tmp_path / "base.json"],
                 ["calibrate", demo / "stand.csv", "--base", tmp_path / "base.json", "-o", tmp_path / "t.json"]):
        run_plumb(*args)
    base = plumb.load_base(str(tmp_path / "base.json"))
    table = plumb.calibrate(**plumb.load_stand(str(demo / "stand.csv")), base=base)
    want = json.loads((tmp_path / "t.json").read_text())
    assert "base" in want
    assert without_source(json.loads(table.to_json())) == without_source(want)
    table = plumb.load_table(str(tmp_path / "t.json"))
    g, b = triads(demo / "check.csv")
    added, cli = cli_columns(tmp_path / "t.json", demo / "check.csv")
    assert_same_columns(plumb.correct(table, g, b), added, cli, "")
    assert_same_columns(plumb.correct(table, g, b, base=base), added, cli, "")  # the same base: allowed
    run_plumb("simulate", "tumble", "--seed", "2", "-o", tmp_path / "other.csv")
    run_plumb("base", tmp_path / "other.csv", "-o", tmp_path / "other.json")
    with pytest.raises(ValueError, match="was built on the base calibration"):
        plumb.correct(table, g, b, base=plumb.load_base(str(tmp_path / "other.json")))
    want = json.loads(run_plumb("evaluate", tmp_path / "t.json", demo / "check.csv", "--json").stdout)
    got = plumb.evaluate(table, **plumb.load_check(str(demo / "check.csv")))
    got.pop("check"), want.pop("check")
    assert got == want
