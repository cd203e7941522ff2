from pythonfmu import Fmi2Causality, Fmi2Variability, Fmi2Slave, Real


class Lag(Fmi2Slave):
    """First-order lag y' = (k u - y) / T, explicit Euler over each step."""

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.k = 2.0
        self.T = 0.5
        self.u = 0.0
        self.y = 0.0
        self.register_variable(Real("k", causality=Fmi2Causality.parameter, variability=Fmi2Variability.tunable))
        self.register_variable(Real("T", causality=Fmi2Causality.parameter, variability=Fmi2Variability.tunable))
        self.register_variable(Real("u", causality=Fmi2Causality.input))
        self.register_variable(Real("y", causality=Fmi2Causality.output))

    def do_step(self, current_time, step_size):
        self.y += step_size * (self.k * self.u - self.y) / self.T
        return True
