"""fathom.Controller: an optional base for Python controllers that declares
their parameters the way the C++ short form does (FATHOM_PARAMS: name,
default, unit, help), so that unknown or mistyped parameters are refused by
name, from Python and from a world file's params="...".

    class Heading(fathom.Controller):
        dofs = "yaw"
        rate = 10.0
        parameters = {
            "kp": (20.0, "N m/rad", "proportional gain"),
            "kd": (10.0, "N m s/rad", "damping gain"),
            "yaw": (0.0, "rad", "heading set-point"),
        }

        def compute(self, state, ref, t, dt):
            return [0, 0, 0, 0, 0, self.kp * (self.yaw - state[5]) - self.kd * state[11]]

    Heading(kp=30)            # self.kp == 30.0, self.kd == 10.0
    Heading(kq=30)            # InputError: Heading: unknown parameter 'kq' (did you mean 'kp'?)
"""
import difflib

from ._fathom import InputError


def _convert(cls_name, name, default, value):
    if isinstance(default, bool):
        if isinstance(value, str):
            if value.lower() in ("true", "1", "yes"):
                return True
            if value.lower() in ("false", "0", "no"):
                return False
            raise InputError("%s: parameter '%s': expected true or false, got %r" % (cls_name, name, value))
        return bool(value)
    if isinstance(default, (int, float)):
        try:
            v = float(value)
        except (TypeError, ValueError):
            raise InputError("%s: parameter '%s': expected a number, got %r" % (cls_name, name, value)) from None
        if isinstance(default, int) and not isinstance(default, bool):
            if v != int(v):
                raise InputError("%s: parameter '%s': expected an integer, got %r" % (cls_name, name, value))
            return int(v)
        return v
    if isinstance(default, str):
        return str(value)
    return value


class Controller:
    """Base class: `parameters` maps each name to (default, unit, help) (or a
    bare default); the constructor sets them as attributes from its keyword
    arguments, converted to the default's type."""

    dofs = None
    rate = 0.0
    parameters = {}

    def __init__(self, **kwargs):
        decl = {k: (v if isinstance(v, tuple) else (v, "", "")) for k, v in type(self).parameters.items()}
        name = type(self).__name__
        for k in kwargs:
            if k not in decl:
                close = difflib.get_close_matches(k, list(decl), n=1, cutoff=0.5)
                hint = " (did you mean '%s'?)" % close[0] if close else ""
                known = ", ".join(sorted(decl)) or "none"
                raise InputError("%s: unknown parameter '%s'%s; its parameters: %s" % (name, k, hint, known))
        for k, (default, _unit, _help) in decl.items():
            setattr(self, k, _convert(name, k, default, kwargs[k]) if k in kwargs else default)

    @classmethod
    def describe(cls):
        """The parameter table, as `fathom plugins` prints a plugin's."""
        rows = ["%s (dofs %s, rate %s Hz)" % (cls.__name__, cls.dofs or "all", cls.rate or "every step")]
        for k, v in cls.parameters.items():
            default, unit, help_ = v if isinstance(v, tuple) else (v, "", "")
            rows.append("  %-16s %-10r %-12s %s" % (k, default, unit, help_))
        return "\n".join(rows)

    def compute(self, state, ref, t, dt):  # pragma: no cover - the subclass's
        raise NotImplementedError("%s.compute(state, ref, t, dt)" % type(self).__name__)
