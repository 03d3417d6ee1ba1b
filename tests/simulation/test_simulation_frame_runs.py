"""Frame impacts against conservation laws, and the exact post-contact solution against the nonlinear run to the end."""

import dataclasses

import numpy as np
import pytest

from racketopt.model.frame.ball import BallLaw, Bed
from racketopt.model.frame.model import build_frame, sheet_of
from racketopt.simulation import frame_runs
from racketopt.simulation.frame_runs import run_frame


def free_frame(frame_config, **setup):
    cfg = frame_config({"model.frame": {"hand": "free", **setup}})
    return build_frame(sheet_of(cfg), cfg.frame)


def momenta(model, runs):
    """Linear and angular (about the butt) momentum of frame, bed and ball at every sample."""
    beam, shapes = model.frame_beam, model.impact_modes.shapes
    t = np.zeros(beam.dofs)
    t[0::2] = 1.0
    r = np.zeros(beam.dofs)
    r[0::2], r[1::2] = beam.nodes, 1.0
    n = model.dynamics.n
    y = runs.states
    eta_d = y[:, n:2 * n]
    lin = np.einsum("i,pis->ps", t @ beam.mass @ shapes, eta_d)
    ang = np.einsum("i,pis->ps", r @ beam.mass @ shapes, eta_d)
    point = model.bed.mass * y[:, 2 * n + 1] + model.ball.mass * y[:, 2 * n + 3]
    x = runs.positions[:, None]
    return lin + point, ang + point * x


def test_a_free_racket_conserves_linear_and_angular_momentum(frame_config):
    model = free_frame(frame_config)
    xs = model.sheet.length - np.array([0.05, 0.17, 0.30])
    runs = run_frame(model, xs, 20.0, keep_states=True)
    lin, ang = momenta(model, runs)
    p0 = model.ball.mass * 20.0
    assert np.max(np.abs(lin - p0)) < 1e-6 * p0
    assert np.max(np.abs(ang - p0 * xs[:, None])) < 1e-6 * p0 * model.sheet.length


def test_without_losses_energy_is_conserved(frame_config):
    base = free_frame(frame_config, damping_ratio=0.0)
    lossless = dataclasses.replace(base, ball=BallLaw(base.ball.stiffness, 1.5, 0.0, 1.0, base.ball.mass),
                                   bed=Bed(base.bed.stiffness, 0.0, base.bed.mass, base.bed.cubic))
    xs = lossless.sheet.length - np.array([0.08, 0.20])
    runs = run_frame(lossless, xs, 25.0, keep_states=True)
    y, n = runs.states, lossless.dynamics.n
    om2 = lossless.impact_modes.omega ** 2
    eta, eta_d = y[:, :n], y[:, n:2 * n]
    zs, vs, zb, vb = (y[:, 2 * n + i] for i in range(4))
    wp = np.einsum("pis,ip->ps", eta, lossless.impact_modes.at(xs).T)
    x = zs - wp
    d = np.maximum(zb - zs, 0)
    k = lossless.ball.stiffness
    linear = (0.5 * np.sum(eta_d ** 2, axis=1) + 0.5 * np.einsum("i,pis->ps", om2, eta ** 2)
              + 0.5 * lossless.bed.mass * vs ** 2 + 0.5 * lossless.bed.stiffness * x ** 2
              + 0.5 * lossless.ball.mass * vb ** 2 + k * d ** 2.5 / 2.5)
    energy = linear + 0.25 * lossless.bed.cubic * x ** 4
    e0 = 0.5 * lossless.ball.mass * 25.0 ** 2
    switch = int(round(frame_runs.CONTACT_WINDOW / (runs.t[1] - runs.t[0])))
    # the collocation while the ball is on: the whole energy, cubic term included (5.5e-7 of it is lost where
    # this ball without a dashpot leaves, its force going to zero as d^1.5; a real ball's crosses zero linearly)
    assert np.max(np.abs(energy[:, :switch + 1] - e0)) < 1e-6 * e0
    # the exact linear solution after: its own energy (the cubic term is dropped) to rounding; a bed that
    # no dashpot calms keeps ringing near the tip, its cubic term over the tolerance: CVODES to the end,
    # the whole energy kept
    assert list(runs.integrated) == [True, False]
    after = linear[1, switch:]
    assert np.max(np.abs(after - after[0])) < 1e-7 * e0
    assert np.max(np.abs(energy[0] - e0)) < 1e-6 * e0


def test_exact_solution_after_release_agrees_with_the_nonlinear_run_to_the_end(frame_pure_drive, monkeypatch):
    from racketopt.analysis.frame_measures import measures
    xs = frame_pure_drive.sheet.length - np.linspace(0.04, 0.34, 7)
    split = measures(run_frame(frame_pure_drive, xs, 15.0))
    monkeypatch.setattr(frame_runs, "CONTACT_WINDOW", 1.0)
    frame_runs._runner.cache_clear()
    whole = measures(run_frame(frame_pure_drive, xs, 15.0))
    frame_runs._runner.cache_clear()
    for name in ("vibration", "shock", "e_apparent", "contact_time"):
        a, b = getattr(split, name), getattr(whole, name)
        assert np.max(np.abs(a - b)) <= 1e-4 * np.max(np.abs(b)), name


def test_numpy_outputs_are_the_casadi_outputs(frame_pure_drive):
    import casadi as ca
    xs = frame_pure_drive.sheet.length - np.array([0.1, 0.25])
    runs = run_frame(frame_pure_drive, xs, 18.0, keep_states=True)
    _, out = frame_pure_drive.dynamics.functions()
    phi = frame_pure_drive.impact_modes.at(xs).T
    for i in range(2):
        for s in (0, 150, 900):
            want = np.array(out(ca.DM(runs.states[i, :, s]), ca.DM(phi[:, i]))).ravel()
            got = np.array([runs.outputs[k][i, s] for k in runs.outputs])
            assert np.allclose(got, want, rtol=1e-12, atol=1e-12)


def test_contact_force_never_pulls(frame_pure_drive):
    runs = run_frame(frame_pure_drive, [frame_pure_drive.sheet.length - 0.05], 30.0)
    assert np.min(runs.outputs["contact_force"]) >= 0.0


def test_one_impact_is_the_same_alone_as_among_others(frame_pure_drive, monkeypatch):
    # the points are mapped in chunks of at most CHUNK: fewer points than a chunk are mapped as they are,
    # more are cut into chunks (the last one padded); each point's run is the same either way, to the
    # integration's tolerance (rtol 1e-7: CVODES' steps differ by the size of the map, not its answer);
    # CVODES in the contact phase (the collocation's own test: test_simulation_frame_contact.py)
    model = dataclasses.replace(frame_pure_drive, setup=dataclasses.replace(frame_pure_drive.setup, contact="cvodes"))
    x = model.sheet.length - np.array([0.17, 0.08, 0.25])
    alone = run_frame(model, x[:1], 20.0)
    together = run_frame(model, x, 20.0)
    monkeypatch.setattr(frame_runs, "CHUNK", 2)                       # chunks of 2: one full, one padded
    chunked = run_frame(model, x, 20.0)
    for name, out in together.outputs.items():
        scale = np.max(np.abs(out))
        assert np.max(np.abs(alone.outputs[name][0] - out[0])) < 1e-6 * scale, name
        assert np.max(np.abs(chunked.outputs[name] - out)) < 1e-6 * scale, name
    assert chunked.outputs["contact_force"].shape == together.outputs["contact_force"].shape


def test_a_ball_speed_per_point_gives_each_point_its_own_run(frame_pure_drive):
    """One call with a speed per point (a compare's nodes) against one call per (point, speed): the same numbers,
    each impact being its own integration (CVODES gives the same digits; the outputs of a batch of other size move
    the 7th digit of the smallest outputs, 2e-7 of the largest); e_A divides by each point's own speed."""
    from racketopt.analysis.frame_measures import measures
    xs = frame_pure_drive.sheet.length - np.array([0.12, 0.17, 0.17, 0.25])
    speeds = np.array([15.0, 20.0, 30.0, 25.0])
    together = run_frame(frame_pure_drive, xs, speeds)
    m = measures(together)
    assert np.array_equal(together.v0, speeds)
    for i, (x, v) in enumerate(zip(xs, speeds)):
        alone = run_frame(frame_pure_drive, [x], v)
        one = measures(alone)
        for name in alone.outputs:
            a, b = together.outputs[name][i], alone.outputs[name][0]
            assert np.max(np.abs(a - b)) <= 1e-6 * np.max(np.abs(b)), name
        for name in ("vibration", "shock", "e_apparent", "contact_time"):
            assert getattr(m, name)[i] == pytest.approx(getattr(one, name)[0], rel=1e-6), name
    assert m.e_apparent[1] != pytest.approx(m.e_apparent[2], rel=1e-3)  # the ball law is not linear in v0


def test_above_25_m_s_the_linear_solution_takes_over_and_agrees_with_the_nonlinear_run_to_the_end(frame_pure_drive,
                                                                                                 monkeypatch):
    """At 30 m/s the bed's cubic term carries 2-3 % of its force when the ball has left, mid-face: the
    exact linear solution takes over there (under the 2 % of earlier runs, CVODES ran those points to
    the end at three times the cost), and the measures are those of the nonlinear model integrated to the end
    (the collocation over the whole window) within the model's own error (the vibration point by point within
    1e-3; the modal truncation's is 4e-3); the contact phase is the same run, so the rest to 1e-9."""
    from racketopt.analysis.frame_measures import measures
    xs = frame_pure_drive.sheet.length - np.linspace(0.10, 0.25, 7)
    runs = run_frame(frame_pure_drive, xs, 30.0, keep_states=True)
    switch = int(np.ceil(frame_runs.CONTACT_WINDOW / (runs.t[1] - runs.t[0])))
    phi = frame_pure_drive.impact_modes.at(xs).T
    share = frame_runs._linear_share(frame_pure_drive, runs.states[:, :, switch:], phi)
    assert np.any(share > 0.02) and np.all(share < frame_runs.LINEAR_TOLERANCE)
    assert not np.any(runs.integrated)
    split = measures(runs)
    monkeypatch.setattr(frame_runs, "CONTACT_WINDOW", 1.0)
    frame_runs._runner.cache_clear()
    whole = measures(run_frame(frame_pure_drive, xs, 30.0))
    frame_runs._runner.cache_clear()
    assert np.allclose(split.vibration, whole.vibration, rtol=1e-3, atol=0)
    for name in ("shock", "e_apparent", "contact_time"):
        assert np.allclose(getattr(split, name), getattr(whole, name), rtol=1e-9, atol=0), name


def test_states_written_into_numpy_are_the_runner_s_own(frame_pure_drive):
    """The runner writes its states into numpy's memory (Function.buffer, not a DM converted): the same
    numbers in the same places as the DM the call returns, for a chunk of several points and speeds."""
    model = frame_pure_drive
    phi = model.impact_modes.at([0.45, 0.52, 0.6]).T
    speeds = np.array([20.0, 25.0, 31.0])
    runner = frame_runs._runner(model, 40, 1, 3)
    dm = np.array(runner(phi, speeds[None, :])).reshape(model.dynamics.n_states, 3, 41).transpose(1, 0, 2)
    states = frame_runs._integrate(model, phi, speeds, 40, 1)
    assert states.shape == (3, model.dynamics.n_states, 41) and np.array_equal(states, dm)
    assert np.all(states[:, -1, 0] == speeds)                     # the ball's speed at first touch, per point


def test_the_hand_over_weighs_the_bed_s_stretch_along_the_tail_not_at_one_instant(frame_pure_drive, monkeypatch):
    """The cubic term's share is taken along the exact solution after the hand-over: with the tolerance
    set between a point's share at 6 ms and its largest share later, that point goes to CVODES to the end,
    and a tolerance above the largest keeps it linear (shares recomputed here from the states)."""
    model = frame_pure_drive
    n = model.dynamics.n
    xs = model.sheet.length - np.array([0.05, 0.12, 0.20])
    phi = model.impact_modes.at(xs).T
    runs = run_frame(model, xs, 40.0, keep_states=True)
    assert not np.any(runs.integrated)
    switch = int(np.ceil(frame_runs.CONTACT_WINDOW / (runs.t[1] - runs.t[0])))
    x = runs.states[:, 2 * n, switch:] - np.einsum("pis,ip->ps", runs.states[:, :n, switch:], phi)
    share = model.bed.cubic * x ** 2 / model.bed.stiffness
    at_hand_over, largest = share[:, 0], share.max(axis=1)
    grows = int(np.argmax(largest / at_hand_over))
    assert largest[grows] > 1.2 * at_hand_over[grows]               # the bed stretches further after 6 ms
    monkeypatch.setattr(frame_runs, "LINEAR_TOLERANCE", 0.5 * (at_hand_over[grows] + largest[grows]))
    routed = run_frame(model, xs, 40.0).integrated
    assert routed[grows] and list(routed) == list(largest >= frame_runs.LINEAR_TOLERANCE)
