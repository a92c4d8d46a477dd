"""The exceptions of sphm: each carries the message the command line prints."""


class Error(Exception):
    """An error of sphm, with the message the command line prints."""


class ConfigError(Error, ValueError):
    """Bad input (the CLI exits with 2): the message names the key, the value and what
    is allowed."""


class RunFailed(Error, RuntimeError):
    """A run that stopped at a step (the CLI exits with 1): the message names the step,
    the particle and the quantity."""
