"""The tests' way of calling the module from several Python threads at once."""
import threading


def run_in_threads(work, count):
    """work(k) for k in range(count), each on its own thread, released together by a barrier so
    that the calls overlap. Returns the results in order; re-raises the first exception a
    thread raised (a thread's failure is never lost as a missing result)."""
    results, errors = [None] * count, []
    barrier = threading.Barrier(count)

    def run(k):
        try:
            barrier.wait()
            results[k] = work(k)
        except BaseException as e:  # noqa: BLE001 - re-raised below, in the test's thread
            errors.append(e)

    threads = [threading.Thread(target=run, args=(k,)) for k in range(count)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    if errors:
        raise errors[0]
    return results
