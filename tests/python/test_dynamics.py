"""The dynamics bindings against the C++ library, the views they return and their errors."""
import os

import numpy as np
import pytest

import cimpc
from conftest import TRAJOPT_DIR, assert_close


def random_state(model, seed):
    rng = np.random.default_rng(seed)
    q = cimpc.random_configuration(model, seed)
    v, a, tau, dv = (rng.standard_normal(model.nv) for _ in range(4))
    return q, v, a, tau, dv


@pytest.mark.parametrize(
    "urdf, floating_base, frame",
    [(cimpc.ACHILLES_URDF, True, "left_foot"), (os.path.join(TRAJOPT_DIR, "acrobot.urdf"), False, None)],
    ids=["achilles_floating", "acrobot_fixed"])
def test_every_algorithm_matches_cpp(reference, urdf, floating_base, frame):
    model = cimpc.load_urdf(urdf, floating_base=floating_base)
    frame = frame or model.frame_names[-1]
    data = cimpc.Data(model)
    q, v, a, tau, dv = random_state(model, 7)
    ref = reference({"kind": "dynamics", "urdf": urdf, "floating_base": floating_base, "q": q.tolist(),
                     "v": v.tolist(), "a": a.tolist(), "tau": tau.tolist(), "dv": dv.tolist(), "frame": frame})
    f_ext = np.zeros((model.nbodies, 6))
    for b in range(1, model.nbodies):
        f_ext[b] = [0.1 * b, -0.2, 0.3, 1.0, 2.0 * b, -3.0]

    assert_close(cimpc.rnea(model, data, q, v, a), ref["tau"], "rnea")
    assert_close(cimpc.rnea(model, data, q, v, a, f_ext), ref["tau_fext"], "rnea with f_ext")
    assert_close(cimpc.generalized_gravity(model, data, q), ref["g"], "generalized_gravity")
    assert_close(cimpc.nonlinear_effects(model, data, q, v), ref["nle"], "nonlinear_effects")
    assert_close(cimpc.crba(model, data, q), ref["M"], "crba")
    assert_close(cimpc.aba(model, data, q, v, tau), ref["ddq"], "aba")
    assert_close(cimpc.aba(model, data, q, v, tau, list(f_ext)), ref["ddq_fext"], "aba with f_ext")
    dtau_dq, dtau_dv, dtau_da = cimpc.compute_rnea_derivatives(model, data, q, v, a)
    assert_close(dtau_dq, ref["dtau_dq"], "dtau_dq")
    assert_close(dtau_dv, ref["dtau_dv"], "dtau_dv")
    assert_close(dtau_da, ref["M"], "dtau_da")
    ddq_dq, ddq_dv, ddq_dtau = cimpc.compute_aba_derivatives(model, data, q, v, tau)
    assert_close(ddq_dq, ref["ddq_dq"], "ddq_dq")
    assert_close(ddq_dv, ref["ddq_dv"], "ddq_dv")
    assert_close(ddq_dtau, ref["ddq_dtau"], "ddq_dtau")

    cimpc.forward_kinematics(model, data, q, v, a)
    cimpc.update_frame_placements(model, data)
    fid = model.frame_id(frame)
    X = cimpc.frame_placement(model, data, fid)
    assert_close(X.R, ref["frame_R"], "frame R")
    assert_close(X.p, ref["frame_p"], "frame p")
    assert_close(data.X_WF[fid].p, ref["frame_p"], "data.X_WF")
    references = {"world": cimpc.ReferenceFrame.WORLD, "local": cimpc.ReferenceFrame.LOCAL,
                  "local_world_aligned": cimpc.ReferenceFrame.LOCAL_WORLD_ALIGNED}
    for name, rf in references.items():
        assert_close(cimpc.frame_jacobian(model, data, fid, rf), ref["J_" + name], "J " + name)
        assert_close(cimpc.frame_velocity(model, data, fid, rf), ref["frame_velocity_" + name], "velocity " + name)
    assert_close(cimpc.frame_classical_acceleration(model, data, fid), ref["frame_acceleration"], "acceleration")
    assert_close(cimpc.center_of_mass(model, data, with_velocity=True), ref["com"], "com")
    assert_close(data.v_com, ref["v_com"], "v_com")
    assert_close(cimpc.center_of_mass_jacobian(model, data), ref["J_com"], "J_com")
    assert_close(cimpc.centroidal_momentum(model, data), ref["h_G"], "h_G")
    assert_close(cimpc.kinetic_energy(model, data), ref["kinetic_energy"], "kinetic energy")
    assert_close(cimpc.potential_energy(model, data), ref["potential_energy"], "potential energy")
    q1 = cimpc.integrate(model, q, dv)
    assert_close(q1, ref["integrate"], "integrate")
    assert_close(cimpc.difference(model, q, q1), ref["difference"], "difference")


def test_consistency_of_the_algorithms():
    model = cimpc.load_urdf(cimpc.ACHILLES_URDF)
    data = cimpc.Data(model)
    q, v, a, tau, _ = random_state(model, 3)
    M = cimpc.crba(model, data, q).copy()
    nle = cimpc.nonlinear_effects(model, data, q, v).copy()
    ddq = cimpc.aba(model, data, q, v, tau)
    np.testing.assert_allclose(M @ ddq + nle, tau, atol=1e-9)
    cimpc.forward_kinematics(model, data, q, v)
    assert cimpc.kinetic_energy(model, data) == pytest.approx(0.5 * v @ M @ v, rel=1e-10)
    p = cimpc.point_jacobian(model, data, model.body_id(model.body_names[3]), np.array([0.1, 0.2, 0.3]))
    assert p.shape == (3, model.nv)
    assert model.total_mass() > 0 and model.has_floating_base()
    assert cimpc.normalize(model, 2 * q)[:4] == pytest.approx(q[:4])


def test_results_are_read_only_views_of_data():
    model = cimpc.load_urdf(cimpc.ACHILLES_URDF)
    data = cimpc.Data(model)
    q, v, a, _, _ = random_state(model, 1)
    tau = cimpc.rnea(model, data, q, v, a)
    assert np.shares_memory(tau, data.tau)
    assert not tau.flags.writeable
    with pytest.raises(ValueError):
        tau[0] = 1.0
    kept = tau.copy()
    cimpc.rnea(model, data, q, v, 2 * a)  # the view follows data
    assert not np.array_equal(tau, kept)
    M = cimpc.crba(model, data, q)
    assert M.flags.f_contiguous and np.shares_memory(M, data.M)
    del data  # the view keeps its Data alive
    assert np.isfinite(M).all() and M.shape == (model.nv, model.nv)


def test_inputs_are_mapped_where_the_docs_say():
    x = np.arange(10.0)
    assert cimpc._cimpc._mapped_address(x) == x.ctypes.data  # contiguous float64: mapped
    strided = np.arange(20.0)[::2]
    assert cimpc._cimpc._mapped_address(strided) != strided.ctypes.data  # strided: copied
    assert cimpc._cimpc._mapped_address([1.0, 2.0]) != 0  # a list is converted
    assert cimpc._cimpc._mapped_address(np.arange(3)) != 0  # integers are converted
    assert cimpc._cimpc._mapped_address(np.zeros((3, 1))) != 0  # a column is copied into a vector
    with pytest.raises(TypeError):
        cimpc._cimpc._mapped_address(np.zeros((3, 2)))  # a matrix is not a vector
    f = np.asfortranarray(np.ones((3, 4)))
    assert cimpc._cimpc._mapped_matrix_address(f) == f.ctypes.data  # Fortran order: mapped
    c = np.ones((3, 4))
    assert cimpc._cimpc._mapped_matrix_address(c) != c.ctypes.data  # C order: copied


def test_errors_have_the_classes_and_messages_of_cpp(tmp_path):
    for name in ["DimensionError", "ParseError", "ConfigError", "NumericalError", "IoError", "LogicError"]:
        assert issubclass(getattr(cimpc, name), cimpc.Error)
    assert issubclass(cimpc.YamlError, cimpc.ConfigError)
    assert issubclass(cimpc.SimulationError, cimpc.NumericalError)
    assert issubclass(cimpc.Error, RuntimeError)

    model = cimpc.load_urdf(cimpc.ACHILLES_URDF)
    data = cimpc.Data(model)
    q = cimpc.neutral(model)
    zero = np.zeros(model.nv)
    with pytest.raises(cimpc.DimensionError, match=rf"wrong size for 'q': expected {model.nq}, got 3"):
        cimpc.rnea(model, data, np.zeros(3), zero, zero)
    with pytest.raises(cimpc.DimensionError, match=r"wrong size for 'v'"):
        cimpc.rnea(model, data, q, np.zeros(5), zero)
    bad = q.copy()
    bad[7] = np.nan
    with pytest.raises(cimpc.NumericalError, match=r"'q' contains NaN or infinite entries"):
        cimpc.crba(model, data, bad)
    with pytest.raises(cimpc.ConfigError, match=r"quaternion of joint .* has norm 2\.0+, expected 1"):
        cimpc.aba(model, data, 2 * q, zero, zero)
    other = cimpc.Data(cimpc.load_urdf(os.path.join(TRAJOPT_DIR, "acrobot.urdf"), floating_base=False))
    with pytest.raises(cimpc.DimensionError, match="Data was built for another model"):
        cimpc.rnea(model, other, q, zero, zero)
    with pytest.raises(cimpc.DimensionError, match="f_ext: expected one spatial force per body"):
        cimpc.rnea(model, data, q, zero, zero, np.zeros((2, 6)))
    with pytest.raises(cimpc.ConfigError, match="no frame named 'nope'"):
        model.frame_id("nope")
    broken = tmp_path / "broken.urdf"
    broken.write_text("<robot name='r'><link name='a'/><joint name='j' type='revolute'><parent link='a'/></joint></robot>")
    with pytest.raises(cimpc.ParseError, match="broken.urdf"):
        cimpc.load_urdf(str(broken))
    with pytest.raises(cimpc.Error, match="missing.urdf"):
        cimpc.load_urdf(str(tmp_path / "missing.urdf"))


def test_docstrings_read_like_the_cpp_docs():
    doc = cimpc.rnea.__doc__
    assert "rnea(model: cimpc._cimpc.Model, data: cimpc._cimpc.Data, q:" in doc
    assert "Inverse dynamics tau = M(q) a + C(q, v) v + g(q) (nv,)" in doc
    assert "(nv, nv)" in cimpc.crba.__doc__
    assert "state layout" in cimpc.Model.__doc__.lower()
