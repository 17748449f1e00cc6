"""step() releases the GIL: other Python threads run meanwhile, and two
simulations step in two threads to the same bits as one after the other."""

import threading

import numpy as np

from conftest import square_builder


def test_python_runs_while_a_simulation_steps():
    b = square_builder(nx=48)
    b.simulation(substeps=400)  # finer cells need shorter explicit steps
    sim = b.build(threads=1)
    done = threading.Event()
    ticks = [0]

    def count():
        while not done.is_set():
            ticks[0] += 1

    counter = threading.Thread(target=count)
    counter.start()
    try:
        before = ticks[0]
        sim.step(1200)  # one long call: with the GIL held, the counter would stand still
        during = ticks[0] - before
    finally:
        done.set()
        counter.join()
    assert during > 1000, f"the counter advanced {during} times while step() ran"


def test_two_simulations_in_two_threads_give_the_serial_bits():
    serial = [square_builder(nx=24).build(threads=1) for _ in range(2)]
    for s in serial:
        s.step(400)
    sims = [square_builder(nx=24).build(threads=1) for _ in range(2)]
    threads = [threading.Thread(target=s.step, args=(400,)) for s in sims]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for a, b in zip(sims, serial):
        np.testing.assert_array_equal(a.positions, b.positions)
