"""Progress reporting for long runs: a tqdm bar on a terminal, plain log lines otherwise."""

from __future__ import annotations

import sys
import time
from typing import TextIO


class Progress:
    """Shows simulated time, steps, ETA and particle-steps per second.

    On a terminal: a tqdm bar over simulated time. Not a terminal (a log file, CI): one line every
    ``log_every`` seconds. ``quiet``: nothing.
    """

    def __init__(
        self,
        t0: float,
        tf: float,
        n_particles: int,
        quiet: bool = False,
        stream: TextIO | None = None,
        log_every: float = 10.0,
    ) -> None:
        self.stream = stream or sys.stderr
        self.quiet = quiet
        self.t0, self.tf, self.n = t0, tf, n_particles
        self.log_every = log_every
        self.start = time.perf_counter()
        self.last = self.start
        self.steps0: int | None = None
        self.bar = None
        if not quiet and getattr(self.stream, "isatty", lambda: False)():
            from tqdm import tqdm

            self.bar = tqdm(
                total=tf - t0,
                initial=0.0,
                unit="t",
                file=self.stream,
                bar_format="{l_bar}{bar}| t={n:.4g}/{total:.4g} [{elapsed}<{remaining}] {postfix}",
            )

    def update(self, t: float, step: int) -> None:
        if self.quiet:
            return
        if self.steps0 is None:
            self.steps0 = step - 1
        now = time.perf_counter()
        elapsed = now - self.start
        rate = (step - self.steps0) * self.n / elapsed if elapsed > 0 else 0.0
        if self.bar is not None:
            if now - self.last > 0.2:
                self.last = now
                self.bar.n = t - self.t0
                self.bar.set_postfix_str(f"step {step}, {rate / 1e6:.3g} M particle-steps/s")
            return
        if now - self.last >= self.log_every:
            self.last = now
            frac = (t - self.t0) / (self.tf - self.t0) if self.tf > self.t0 else 1.0
            eta = elapsed * (1 - frac) / frac if frac > 0 else float("nan")
            print(
                f"edacsph: step {step}, t = {t:.6g} / {self.tf:.6g} ({100 * frac:.0f} %), "
                f"{rate / 1e6:.3g} M particle-steps/s, ETA {eta:.0f} s",
                file=self.stream,
                flush=True,
            )

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
