"""racketopt.simulation.numeric.evaluate against CasADi's own (DM) evaluation."""

import casadi as ca
import numpy as np

from racketopt.simulation import evaluate


def test_dense_outputs_match_the_dm_call():
    x = ca.SX.sym("x", 3)
    y = ca.SX.sym("y", 2, 2)
    f = ca.Function("f", [x, y], [ca.vertcat(x, x**2) @ ca.DM.ones(1, 4), y @ y.T])
    xv, yv = np.array([1.0, 2.0, 3.0]), np.array([[1.0, 2.0], [3.0, 4.0]])
    got = evaluate(f, xv, yv)
    want = [np.array(o) for o in f(xv, yv)]
    for g, w in zip(got, want):
        assert g.shape == w.shape
        np.testing.assert_array_equal(g, w)


def test_structural_zeros_come_back_in_place():
    # a Jacobian with structural zeros: the buffer interface writes nonzeros only, so an
    # undensified output would come back with its entries shifted into the wrong columns
    x = ca.SX.sym("x", 4)
    expr = ca.vertcat(x[0] * x[3], x[2] ** 2)
    f = ca.Function("j", [x], [ca.jacobian(expr, x)])
    assert not f.sparsity_out(0).is_dense()
    xv = np.array([2.0, 5.0, 3.0, 7.0])
    (jac,) = evaluate(f, xv)
    np.testing.assert_array_equal(jac, [[7.0, 0.0, 0.0, 2.0], [0.0, 0.0, 6.0, 0.0]])


def test_bad_input_size_is_rejected():
    x = ca.SX.sym("x", 2)
    f = ca.Function("f", [x], [2 * x])
    try:
        evaluate(f, [1.0, 2.0, 3.0])
    except ValueError as exc:
        assert "2x1" in str(exc)
    else:
        raise AssertionError("a 3-vector for a 2-vector input must be rejected")


def test_one_blas_thread_limits_blas_and_blocks_in_two_threads_take_turns():
    """Inside, BLAS has one thread; a second thread's block waits for the first to end (OpenBLAS takes the limit
    back only from the thread that set it), and afterwards BLAS is as it was. (What a thread other than the main
    one reads of the limit differs between OpenBLAS versions: not asserted.)"""
    import threading

    from threadpoolctl import threadpool_info

    from racketopt.simulation.numeric import one_blas_thread

    def blas_threads():
        return [i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas"]

    before = blas_threads()
    order = []

    def second():
        with one_blas_thread():
            order.append(("second", blas_threads()))

    with one_blas_thread():
        with one_blas_thread():                                      # nested: the outer block keeps the limit
            pass
        other = threading.Thread(target=second)
        other.start()
        other.join(0.3)
        assert other.is_alive() and not order                     # waiting for this block
        order.append(("first", blas_threads()))
    other.join(5)
    assert [name for name, _ in order] == ["first", "second"]
    assert all(n == 1 for n in order[0][1])
    assert blas_threads() == before
