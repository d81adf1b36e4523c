"""A Python policy for `cambench run --python-policy python/examples/cautious.py:Cautious`: one
along-track burn when a predicted Pc ahead exceeds a threshold (docs/python.md)."""


class Cautious:
    """burns once along-track when a predicted Pc exceeds pc"""

    name = "cautious"  # its name in specs and episodes.csv
    parameters = {"pc": (1e-4, "trigger: predicted Pc of one conjunction"), "dv": (0.1, "burn [m/s]")}
    needs = ("predictions",)  # any of predictions, features, truth

    def __init__(self, pc=1e-4, dv=0.1):
        self.pc, self.dv = pc, dv

    def reset(self, info):  # info: cambench.EpisodeInfo
        self.burned = False

    def act(self, obs):  # obs: cambench.Observation
        risky = any(c.found and c.pc > self.pc for c in obs.predictions)
        if risky and not self.burned and obs.fuel_left_mps >= self.dv:
            self.burned = True
            return (0.0, self.dv, 0.0, 1728.0)  # dv_R, dv_T, dv_N [m/s], wait [s]
        return 0  # or an index of the paper's 625-action grid (0: coast one base step)


if __name__ == "__main__":
    import sys

    import cambench

    bank = cambench.generate(int(sys.argv[1]) if len(sys.argv) > 1 else 10, seed=1, randomised=1)
    report = cambench.run(bank, ["noop", "threshold", Cautious], out="cautious-run", seeds=(0, 1), threads=2)
    print(report, "-> cautious-run/summary.csv")
