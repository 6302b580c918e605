"""Dynamics quick start: load Achilles, evaluate the rigid-body algorithms, check them.

    PYTHONPATH=build/python python3 examples/python/quickstart.py
"""
import argparse
import os

import numpy as np

import cimpc


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="accepted for CI (this example is quick anyway)")
    parser.add_argument("--out", help="folder for a text summary (optional)")
    args = parser.parse_args()

    model = cimpc.load_urdf(cimpc.ACHILLES_URDF)  # floating base: q = [quat w,x,y,z, p, joints]
    data = cimpc.Data(model)
    print(f"{model}: {model.total_mass():.2f} kg, {model.nbodies - 1} bodies")

    q = cimpc.random_configuration(model, seed=1)
    rng = np.random.default_rng(1)
    v, a = rng.standard_normal(model.nv), rng.standard_normal(model.nv)

    tau = cimpc.rnea(model, data, q, v, a).copy()  # views of data: copy() to keep them
    M = cimpc.crba(model, data, q).copy()
    nle = cimpc.nonlinear_effects(model, data, q, v).copy()
    assert np.allclose(M @ a + nle, tau), "rnea = M a + C v + g"
    ddq = cimpc.aba(model, data, q, v, tau)
    assert np.allclose(ddq, a), "aba inverts rnea"
    dtau_dq, dtau_dv, _ = cimpc.compute_rnea_derivatives(model, data, q, v, a)

    cimpc.forward_kinematics(model, data, q, v)
    cimpc.update_frame_placements(model, data)
    foot = model.frame_id("left_foot")
    X = cimpc.frame_placement(model, data, foot)
    J = cimpc.frame_jacobian(model, data, foot, cimpc.ReferenceFrame.LOCAL_WORLD_ALIGNED)
    assert np.allclose(J @ v, cimpc.frame_velocity(model, data, foot)), "J v is the frame velocity"
    com = cimpc.center_of_mass(model, data)
    lines = [
        f"|tau| = {np.linalg.norm(tau):.3f}, cond(M) = {np.linalg.cond(M):.3g}",
        f"|dtau/dq| = {np.linalg.norm(dtau_dq):.3f}, |dtau/dv| = {np.linalg.norm(dtau_dv):.3f}",
        f"left foot at {np.round(X.p, 3)}, COM at {np.round(com, 3)}",
        f"kinetic energy {cimpc.kinetic_energy(model, data):.3f} J",
    ]
    print("\n".join(lines))
    if args.out:
        os.makedirs(args.out, exist_ok=True)
        with open(os.path.join(args.out, "quickstart.txt"), "w") as f:
            f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
