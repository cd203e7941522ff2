from pythonfmu import Boolean, Fmi2Causality, Fmi2Slave, Fmi2Variability, Integer


class Relay(Fmi2Slave):
    """Doubles an Integer and negates a Boolean at each step (no feedthrough)."""

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.k = 0
        self.b = False
        self.k2 = 0
        self.b2 = True
        self.register_variable(Integer("k", causality=Fmi2Causality.input, variability=Fmi2Variability.discrete))
        self.register_variable(Boolean("b", causality=Fmi2Causality.input, variability=Fmi2Variability.discrete))
        self.register_variable(Integer("k2", causality=Fmi2Causality.output, variability=Fmi2Variability.discrete))
        self.register_variable(Boolean("b2", causality=Fmi2Causality.output, variability=Fmi2Variability.discrete))

    def do_step(self, current_time, step_size):
        self.k2 = 2 * self.k
        self.b2 = not self.b
        return True
