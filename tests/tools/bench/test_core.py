"""The bench harness: setup runs once before the timed calls; a skipped bench prints its reason
instead of figures and is not run; a note the bench rewrites is what is printed."""
import tools.bench.__main__ as bench_main
from tools.bench.core import Bench, run_bench


def test_setup_runs_once_before_warmup_and_timed_calls():
    calls = []
    b = Bench("x", lambda: calls.append("fn"), n=3, warmup=2, setup=lambda: calls.append("setup"))
    med, p10, p90 = run_bench(b)
    assert calls == ["setup"] + ["fn"] * 5
    assert 0 <= p10 <= med <= p90


def test_a_skipped_bench_prints_its_reason_and_does_not_run(monkeypatch, capsys):
    ran = []

    class Mod:
        @staticmethod
        def benchmarks(cfg):
            b = Bench("alpha ran", lambda: ran.append(1), n=1, warmup=0)

            def fn():
                ran.append(2)
                b.note = "rewritten note"
            b.fn = fn
            return [Bench("alpha skipped", lambda: ran.append(0), skip="no model: run make models"), b]

    monkeypatch.setattr(bench_main, "discover", lambda: [Mod])
    assert bench_main.main(["alpha"]) == 0
    out = capsys.readouterr().out
    assert "alpha skipped" in out and "SKIPPED: no model: run make models" in out
    assert "(rewritten note)" in out
    assert ran == [2]
