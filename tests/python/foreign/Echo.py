from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, String


class Echo(Fmi2Slave):
    """Repeats its String input, upper-cased, at each step (no feedthrough)."""

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.text = ""
        self.echo = ""
        self.register_variable(String("text", causality=Fmi2Causality.input, variability=Fmi2Variability.discrete))
        self.register_variable(String("echo", causality=Fmi2Causality.output, variability=Fmi2Variability.discrete))

    def do_step(self, current_time, step_size):
        self.echo = self.text.upper()
        return True
