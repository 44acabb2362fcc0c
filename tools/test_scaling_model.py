"""The scaling model of `bench paper` (tools/scaling_model.py): what it predicts and what it fits."""

import math

from scaling_model import LocalBench, Run, ScalingModel, normal_order_statistic


def run(p, median, compute, imbalance, io, resamplings=0, bytes_per_resampling=0.0, steps=10,
        task_cpu=math.nan, other_cpu=math.nan):
    return Run(p, steps, median, compute + imbalance, compute, io, imbalance, 0.0, resamplings,
               bytes_per_resampling, 0.0, 0.0, task_cpu, other_cpu)


def test_one_task_is_the_serial_compute_plus_the_io_of_one_task():
    model = ScalingModel(c=2.0, sigma=1.0, io_a=3.0, io_b=0.5, phi=0.0, beta=0.0)
    assert model.predict(1, 100, cores=2, bandwidth=1.0) == 2.0 * 100 + 3.0 + 0.5


def test_tasks_beyond_the_cores_do_not_divide_the_compute_further():
    model = ScalingModel(c=2.0, sigma=0.0, io_a=0.0, io_b=0.0, phi=0.0, beta=0.0)
    assert model.predict(2, 100, cores=2, bandwidth=1.0) == 100.0
    assert model.predict(8, 100, cores=2, bandwidth=1.0) == 100.0
    assert model.predict(8, 100, cores=8, bandwidth=1.0) == 25.0


def test_the_rest_of_a_readings_work_shares_the_cores_with_the_tasks():
    model = ScalingModel(c=1.0, sigma=0.0, io_a=0.0, io_b=0.0, phi=0.0, beta=0.0, rest_a=20.0, rest_b=5.0)
    # one task: the second core takes the rest, the task is its particles' compute
    assert model.predict(1, 100, cores=2, bandwidth=1.0) == 100.0
    # two tasks on two cores: the particles' 100 ms and the rest's 30 ms spread over both
    assert model.predict(2, 100, cores=2, bandwidth=1.0) == 65.0
    # oversubscribed: the rest grows with the tasks, the cores stay two
    assert model.predict(8, 100, cores=2, bandwidth=1.0) == 80.0


def test_the_expected_order_statistics_of_normals_are_the_known_ones():
    assert math.isclose(normal_order_statistic(1, 2), 1 / math.sqrt(math.pi), rel_tol=1e-9)
    assert math.isclose(normal_order_statistic(1, 3), 3 / (2 * math.sqrt(math.pi)), rel_tol=1e-9)
    assert abs(normal_order_statistic(2, 3)) < 1e-9
    assert math.isclose(normal_order_statistic(4, 4), -normal_order_statistic(1, 4), rel_tol=1e-9)
    assert normal_order_statistic(1, 1) == 0.0


def test_with_a_core_each_the_slowest_task_leads_by_the_expected_largest_of_their_costs():
    model = ScalingModel(c=1.0, sigma=0.5, io_a=0.0, io_b=0.0, phi=0.0, beta=0.0)
    lead = model.predict(4, 100, cores=4, bandwidth=1.0) - 25.0
    assert math.isclose(lead, 0.5 * math.sqrt(25) * normal_order_statistic(1, 4))


def test_with_more_tasks_than_cores_a_core_idles_only_once_fewer_tasks_are_left():
    model = ScalingModel(c=1.0, sigma=0.5, io_a=0.0, io_b=0.0, phi=0.0, beta=0.0)
    # two cores shared by four tasks: the second core idles while the costliest task finishes
    # what it has beyond the second costliest; the step's extra is half that
    gap = normal_order_statistic(1, 4) - normal_order_statistic(2, 4)
    assert math.isclose(model.predict(4, 100, cores=2, bandwidth=1.0) - 50.0, 0.5 * math.sqrt(25) * gap / 2)
    assert model.predict(4, 100, cores=2, bandwidth=1.0) < model.predict(2, 100, cores=2, bandwidth=1.0)
    # one core: it never idles, whatever the spread
    assert model.predict(4, 100, cores=1, bandwidth=1.0) == 100.0


def test_map_transfer_grows_with_the_share_of_particles_that_change_task():
    model = ScalingModel(c=0.0, sigma=0.0, io_a=0.0, io_b=0.0, phi=0.5, beta=1000.0)
    assert model.predict(1, 100, cores=1, bandwidth=10.0) == 0.0
    assert math.isclose(model.predict(2, 100, cores=2, bandwidth=10.0), 0.5 * 1000 * 100 * 0.5 / 10)
    # a faster link, a proportionally smaller term
    assert math.isclose(model.predict(4, 100, cores=4, bandwidth=100.0),
                        model.predict(4, 100, cores=4, bandwidth=10.0) / 10)


def test_the_fit_recovers_the_parameters_of_measurements_made_by_the_model():
    truth = ScalingModel(c=3.0, sigma=0.8, io_a=2.0, io_b=0.25, phi=0.5, beta=4000.0, rest_a=6.0, rest_b=1.5)
    n = 60
    runs = {}
    for p in (1, 2, 3, 4):
        lead = truth.lead(p, n, cores=p)
        moved = truth.beta * n * (1 - 1 / p)
        rest = truth.rest_a + truth.rest_b * p
        # the tasks' threads take a third of the rest (their tuple handling), the others the remainder
        runs[p] = run(p, truth.predict(p, n, cores=p, bandwidth=1e9), truth.c * n / p, lead,
                      truth.io_a + truth.io_b * p, resamplings=5, bytes_per_resampling=moved,
                      task_cpu=truth.c * n + rest / 3, other_cpu=2 * rest / 3)
    # the serial core measured at a worse moment: c comes from the p = 1 run of the same series
    fitted = ScalingModel.fit(LocalBench(serial_ms=2 * truth.c * n, serial_evaluations=(0, 0), probe=2.0, runs=runs), n, cores=4)
    for name in ("c", "sigma", "io_a", "io_b", "phi", "beta", "rest_a", "rest_b"):
        assert math.isclose(getattr(fitted, name), getattr(truth, name), rel_tol=1e-9, abs_tol=1e-9), name


def test_without_measured_cpu_the_rest_is_left_out():
    runs = {p: run(p, 100.0 / p, 100.0 / p, 0.0, 1.0) for p in (1, 2)}
    fitted = ScalingModel.fit(LocalBench(serial_ms=100.0, serial_evaluations=(0, 0), probe=2.0, runs=runs), 50, cores=2)
    assert (fitted.rest_a, fitted.rest_b) == (0.0, 0.0)


def test_the_spread_of_particle_costs_is_fitted_where_each_task_has_a_core():
    n = 60
    lead2 = 0.5 * math.sqrt(n / 2) * normal_order_statistic(1, 2)
    runs = {1: run(1, 60.0, 60.0, 0.0, 1.0), 2: run(2, 30.0 + lead2, 30.0, lead2, 1.0),
            # four tasks on two cores: a descheduled task lags far more than its particles explain
            4: run(4, 40.0, 15.0, 25.0, 1.0)}
    fitted = ScalingModel.fit(LocalBench(serial_ms=60.0, serial_evaluations=(0, 0), probe=1.9, runs=runs), n, cores=2)
    assert math.isclose(fitted.sigma, 0.5)


def test_the_io_of_other_runs_replaces_the_fitted_line_and_nothing_else():
    model = ScalingModel(c=1.0, sigma=0.5, io_a=1.0, io_b=0.5, phi=0.0, beta=0.0, rest_a=3.0)
    cluster = [run(p, 0.0, 0.0, 0.0, 2.0 + 4.0 * p) for p in (1, 2, 3)]
    there = model.with_io(cluster)
    assert (there.io_a, there.io_b) == (2.0, 4.0)
    assert math.isclose(there.predict(2, 100, cores=2, bandwidth=1.0) - model.predict(2, 100, cores=2, bandwidth=1.0),
                        (2.0 + 4.0 * 2) - (1.0 + 0.5 * 2))
