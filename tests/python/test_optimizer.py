"""The optimizer bindings: problem files and Python-built problems against the C++ solve,
warm starts, statistics and errors."""
import os
import threading

import numpy as np
import pytest

import cimpc
from conftest import TRAJOPT_DIR, assert_close

PENDULUM = os.path.join(TRAJOPT_DIR, "pendulum.yaml")
HOPPER = os.path.join(TRAJOPT_DIR, "hopper.yaml")


@pytest.mark.parametrize("problem", [PENDULUM, HOPPER], ids=["pendulum", "hopper_with_contact"])
def test_problem_file_solves_as_in_cpp(reference, problem):
    config = cimpc.load_trajopt(problem)
    config.solver.max_iterations = 30
    solution = cimpc.solve_trajopt(config)
    ref = reference({"kind": "trajopt", "problem": problem})  # its own budget: compare the prefix
    costs = solution.stats["iterations"]["cost"]
    assert_close(costs, ref["iteration_costs"][: len(costs)], "iteration costs")
    full = cimpc.load_trajopt(problem)
    whole = cimpc.solve_trajopt(full)
    assert_close(whole.q, ref["q"], "q")
    assert whole.cost == ref["cost"]
    assert whole.stats["num_iterations"] == ref["num_iterations"]


def test_problem_from_python_values_equals_the_file():
    config = cimpc.load_trajopt(PENDULUM)
    model = cimpc.load_urdf(os.path.join(TRAJOPT_DIR, "pendulum.urdf"), floating_base=False)
    problem = cimpc.ProblemDefinition()
    problem.num_steps = 40
    problem.time_step = 0.05
    problem.q_init = [0.0]
    problem.v_init = [0.0]
    problem.q_nom = np.full((41, 1), 3.1415)
    problem.v_nom = np.zeros((41, 1))
    problem.Qq, problem.Qv, problem.R = [0.0], [0.1], [5.0]
    problem.Qf_q, problem.Qf_v = [10.0], [0.1]
    parameters = cimpc.SolverParameters()
    parameters.max_iterations = 50
    parameters.scaling_method = cimpc.ScalingMethod.DOUBLE_SQRT
    solution = cimpc.TrajectoryOptimizer(model, problem, parameters).solve()
    from_file = cimpc.solve_trajopt(config)
    np.testing.assert_array_equal(solution.q, from_file.q)
    assert solution.q.shape == (41, 1) and solution.v.shape == (41, 1) and solution.tau.shape == (40, 1)
    assert solution.q[-1, 0] == pytest.approx(3.1415, abs=0.1)  # swung up
    stats = solution.stats
    assert stats["status"] == solution.status == "max_iterations"
    assert len(stats["iterations"]["cost"]) == stats["num_iterations"] == 50
    assert stats["final_cost"] < stats["initial_cost"]


def test_environment_from_python_and_contact_forces():
    config = cimpc.load_trajopt(HOPPER)
    ground = cimpc.Environment(half_spaces=[cimpc.HalfSpace(n=[0, 0, 1], h=0.0, name="ground")])
    config.solver.max_iterations = 10
    optimizer = cimpc.TrajectoryOptimizer(config.model, config.problem, config.solver, ground)
    assert optimizer.has_contact() and optimizer.num_steps == config.problem.num_steps
    solution = optimizer.solve()
    ns = len(config.model.contact_sphere_names)
    assert solution.contact_forces.shape == (config.problem.num_steps + 1, ns, 3)
    assert np.isfinite(solution.contact_forces).all()
    assert solution.contact_forces[:, :, 2].max() > 0  # the ground pushes up somewhere


def test_set_environment_equals_an_optimizer_built_with_it():
    config = cimpc.load_trajopt(HOPPER)
    low = cimpc.Environment(half_spaces=[cimpc.HalfSpace(n=[0, 0, 1], h=0.0)])
    high = cimpc.Environment(half_spaces=[cimpc.HalfSpace(n=[0, 0, 1], h=1.0)])  # over the foot
    moved = cimpc.TrajectoryOptimizer(config.model, config.problem, config.solver, low)
    built = cimpc.TrajectoryOptimizer(config.model, config.problem, config.solver, high)
    q = [config.problem.q_init] * (config.problem.num_steps + 1)
    before = moved.calc_cost(q)
    moved.set_environment(high)
    assert moved.calc_cost(q) == built.calc_cost(q) != before
    with pytest.raises(cimpc.ConfigError, match="shape counts"):
        moved.set_environment(cimpc.Environment())


def test_warm_start_continues_where_the_last_solve_stopped():
    config = cimpc.load_trajopt(PENDULUM)
    config.solver.max_iterations = 5
    optimizer = cimpc.TrajectoryOptimizer(config.model, config.problem, config.solver)
    state = optimizer.make_state()
    first = optimizer.solve(state)
    second = optimizer.solve(state)  # the state carries the iterate, radius and scaling
    assert second.stats["initial_cost"] == first.stats["final_cost"]
    assert second.cost < first.cost
    warm = state.warm_start
    assert warm.q.shape == (41, 1) and warm.scaling.shape == (41,) and warm.trust_region_radius > 0
    again = optimizer.make_state()
    optimizer.set_warm_start(again, warm)
    third = optimizer.solve(again)
    assert third.stats["initial_cost"] == second.stats["final_cost"]
    guessed = optimizer.solve(initial_guess=second.q)  # a previous solution as the guess
    assert guessed.stats["initial_cost"] == pytest.approx(second.cost, rel=1e-12)


def test_solve_releases_the_gil():
    config = cimpc.load_trajopt(HOPPER)
    config.solver.max_iterations = 200
    ticks = 0
    worker = threading.Thread(target=cimpc.solve_trajopt, args=(config,))
    worker.start()
    while worker.is_alive():
        ticks += 1
    worker.join()
    assert ticks > 1000, f"the main thread ran only {ticks} times during the solve"


def test_uneven_knots_equal_the_even_grid_when_all_equal_and_differ_otherwise(tmp_path):
    config = cimpc.load_trajopt(PENDULUM)
    parameters = cimpc.SolverParameters()
    parameters.max_iterations = 10
    even = cimpc.TrajectoryOptimizer(config.model, config.problem, parameters).solve()
    listed = cimpc.load_trajopt(PENDULUM).problem
    listed.time_steps = [listed.time_step] * listed.num_steps
    same = cimpc.TrajectoryOptimizer(config.model, listed, parameters).solve()
    np.testing.assert_array_equal(same.q, even.q)
    uneven = cimpc.load_trajopt(PENDULUM).problem
    uneven.time_steps = [0.025] * 20 + [0.075] * 20  # the same 2 s, fine then coarse
    assert uneven.knot_time(40) == pytest.approx(2.0)
    assert uneven.knot_time(20) == pytest.approx(0.5)
    solution = cimpc.TrajectoryOptimizer(config.model, uneven, parameters).solve()
    assert solution.q.shape == (41, 1)
    assert solution.stats["final_cost"] < solution.stats["initial_cost"]
    assert not np.array_equal(solution.q, even.q)
    solution.write(str(tmp_path), config.model, uneven)  # the time column at the knots' times
    times = np.loadtxt(tmp_path / "q.csv", delimiter=",", skiprows=1)[:, 0]
    np.testing.assert_allclose(times, [uneven.knot_time(k) for k in range(41)], rtol=0, atol=0)
    assert times[21] - times[20] == pytest.approx(0.075)
    uneven.time_steps = [0.05] * 39
    with pytest.raises(cimpc.DimensionError, match="time_steps"):
        cimpc.TrajectoryOptimizer(config.model, uneven, parameters)


def test_running_weights_of_one_change_nothing_and_a_discount_changes_the_plan():
    config = cimpc.load_trajopt(PENDULUM)
    parameters = cimpc.SolverParameters()
    parameters.max_iterations = 10
    plain = cimpc.TrajectoryOptimizer(config.model, config.problem, parameters).solve()
    ones = cimpc.load_trajopt(PENDULUM).problem
    ones.running_weights = [1.0] * ones.num_steps
    np.testing.assert_array_equal(cimpc.TrajectoryOptimizer(config.model, ones, parameters).solve().q, plain.q)
    discounted = cimpc.load_trajopt(PENDULUM).problem
    discounted.running_weights = list(np.exp(-np.arange(discounted.num_steps) * discounted.time_step / 0.5))
    solution = cimpc.TrajectoryOptimizer(config.model, discounted, parameters).solve()
    assert solution.stats["final_cost"] < solution.stats["initial_cost"]
    assert not np.array_equal(solution.q, plain.q)
    discounted.running_weights = [1.0] * (discounted.num_steps - 1)
    with pytest.raises(cimpc.DimensionError, match="running_weights"):
        cimpc.TrajectoryOptimizer(config.model, discounted, parameters)
    discounted.running_weights = [-1.0] * discounted.num_steps
    with pytest.raises(cimpc.ConfigError, match="running_weights"):
        cimpc.TrajectoryOptimizer(config.model, discounted, parameters)


def test_optimizer_errors_name_the_field():
    config = cimpc.load_trajopt(PENDULUM)
    problem = config.problem
    problem.num_steps = 0
    with pytest.raises(cimpc.ConfigError, match="num_steps"):
        cimpc.TrajectoryOptimizer(config.model, problem)
    problem = cimpc.load_trajopt(PENDULUM).problem
    problem.q_init = [0.0, 1.0]
    with pytest.raises(cimpc.DimensionError, match="q_init"):
        cimpc.TrajectoryOptimizer(config.model, problem)
    parameters = cimpc.SolverParameters()
    parameters.max_iterations = -1
    with pytest.raises(cimpc.ConfigError, match="max_iterations"):
        cimpc.TrajectoryOptimizer(config.model, cimpc.load_trajopt(PENDULUM).problem, parameters)
    with pytest.raises(cimpc.ConfigError, match="normal"):
        cimpc.Environment(half_spaces=[cimpc.HalfSpace(n=[0, 0, 2])])


def test_yaml_errors_carry_file_and_line(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("urdf: pendulum.urdf\nfloating_base: false\nproblem:\n  N: -3\n")
    with pytest.raises(cimpc.YamlError) as error:
        cimpc.load_trajopt(str(bad))
    assert error.value.file == str(bad)
    assert error.value.line >= 1
    assert str(error.value).startswith(str(bad) + ":")
