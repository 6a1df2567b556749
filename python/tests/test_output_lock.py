"""One run per output folder from Python: a second run into a folder that a run of this
process holds raises ValueError naming the holder's process id (the lock conflicts between
threads of one process), and the folder is free again once the first run has returned."""

import os
import threading

import shearer

# A short steady cut: 0.04 s at 2 kHz output, 81 rows.
SHORT_S = 0.04
RATE_HZ = 2000


def test_a_second_run_into_a_held_folder_raises_naming_the_pid(tmp_path):
    out = str(tmp_path / "shared")
    second = {}

    def other_thread():
        try:
            shearer.steady_cut(duration=SHORT_S, output_rate=RATE_HZ, no_progress=True, out=out)
            second["result"] = "ran"
        except ValueError as e:
            second["result"] = str(e)

    def on_output(t, values):
        # While the first run holds the folder: a run from another thread, waited for here.
        if not second:
            second["started"] = True
            t2 = threading.Thread(target=other_thread)
            t2.start()
            t2.join()

    first = shearer.steady_cut(duration=SHORT_S, output_rate=RATE_HZ, no_progress=True, out=out,
                               on_output=on_output, signals=["n_m_rpm"])
    assert first.completed
    assert "process %d" % os.getpid() in second["result"]
    assert out in second["result"]
    # The first run's files are whole, and the folder takes the next run.
    again = shearer.steady_cut(duration=SHORT_S, output_rate=RATE_HZ, no_progress=True, out=out)
    assert again.completed
    assert not os.path.exists(os.path.join(out, ".shearer-run.lock"))
