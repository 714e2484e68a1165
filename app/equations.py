"""The problem of a case as equations (Markdown with LaTeX, rendered by MathJax in the page).

The dynamics are those implemented in :mod:`problems.spinweb.hub_coiled` (thesis Eqs. 3.39–3.43)
and :mod:`problems.spinweb.spool_coiled` (Eqs. 3.34–3.35); the web OCP's cost and constraints
are those built by :func:`problems.spinweb.ocp.web_ocp`; a benchmark OCP shows its own
expressions as written in its case file.
"""

from __future__ import annotations

from typing import Any

from .casework import case_kind

HUB_COILED = r"""
**Hub-coiled arms** (thesis §3.2.4), state $x = (\omega, \alpha, \dot\alpha)$, control $M$;
$a(L)$, $b(L)$ the mass and first mass moment of the uncoiled web, $J_0 = J_{hub} + a(L_{max})r^2$.

Coiled clockwise, $\alpha < -\pi/2$ (Eqs. 3.41–3.43), $L = L_{max} + r(\alpha + \pi/2)$:

$$
\dot\omega = \frac{M - b\,r\,(\omega + \dot\alpha)^2}{J_0}, \qquad
\ddot\alpha = -\dot\omega + \frac{a}{b}\,r\,(\omega^2 - \dot\alpha^2)
$$


Straight, $|\alpha| \le \pi/2$ (Eqs. 3.39–3.40), $L = L_{max}$:

$$
\dot\omega = \frac{M + r\sin\alpha\,\big(a\,r\,\omega^2\cos\alpha + b(\omega+\dot\alpha)^2\big)}
{J_{hub} + a\,r^2\sin^2\alpha}
$$

$$
\ddot\alpha = -\dot\omega - \frac{a}{b}\,r\,(\dot\omega\cos\alpha + \omega^2\sin\alpha)
$$


Arm tension (Eq. 3.19):
$nN = a\,r\,(\omega^2\cos\alpha - \dot\omega\sin\alpha) + b(\omega+\dot\alpha)^2$;
power $P = M\omega$ (Eq. 3.5).
"""

SPOOL_COILED = r"""
**Spool-coiled arms** (thesis §3.2.3), state $x = (\omega, \phi, \dot\phi, L, \dot L)$, controls
$M$ and the spool tension $nN$; $J(L) = J_{hub} + (a(L_{max}) - a(L))\,r^2$ (Eqs. 3.34–3.35):

$$
\dot\omega = \frac{M + r\,nN\sin\phi}{J(L)}
$$

$$
\ddot\phi = -\dot\omega - \frac{a}{b}\big(r(\dot\omega\cos\phi + \omega^2\sin\phi)
+ 2\dot L(\omega + \dot\phi)\big)
$$

$$
\ddot L = r(\omega^2\cos\phi - \dot\omega\sin\phi) + \frac{b}{a}(\omega+\dot\phi)^2
- \frac{nN}{a}, \qquad 0 < L \le L_{max}
$$

"""

LAWS = {
    "none": r"M = 0",
    "constant": r"M = M_c",
    "mk": r"M = \hat M\,(1 - \omega/\omega_0)",
    "mk-power": r"M = \hat M\,\operatorname{sign}(1 - \omega/\omega_0)\,|1 - \omega/\omega_0|^k",
    "mk-modified": r"M = \max\big(0,\ \hat M\,(1 - \omega/\omega_f)\big)",
    "spool-hedgepeth": r"M = \hat M \operatorname{clip}\big((t_r + t_{ramp} - t)/t_{ramp},0,1\big)",
    "tabulated": r"M = M(t) \text{ interpolated in a table}",
}


def _value(table: dict[str, Any], name: str) -> Any:
    entry = table.get(name)
    return entry.get("value") if isinstance(entry, dict) else entry


def _number(value: Any, unit: str) -> str:
    if value is None:
        return r"\text{default}"
    try:
        return rf"{float(value):.6g}\ \mathrm{{{unit}}}" if unit else f"{float(value):.6g}"
    except (TypeError, ValueError):
        return rf"\text{{{value}}}"


def _dynamics(data: dict[str, Any]) -> str:
    kind = data.get("model", {}).get("kind", "hub-coiled")
    return SPOOL_COILED if kind == "spool-coiled" else HUB_COILED


def _web_ocp(data: dict[str, Any]) -> str:
    p, ocp = data.get("parameters", {}), data.get("ocp", {})
    cost = r"J = \int_0^{t_f} M^2\,dt"
    if ocp.get("cost") == "torque-and-rate":
        weight = _number(ocp.get("rate_weight", 0.0), "")
        cost = rf"J = \int_0^{{t_f}} \big(M^2 + w(\omega-\omega_f)^2\big)\,dt, \quad w = {weight}"
    t_f = "free" if ocp.get("free_final_time") else _number(_value(p, "final_time"), "s")
    torque_unit = r"N\,m"
    return rf"""
**Cost** (Eq. 3.44):
$$
{cost}
$$


**Constraints**: two phases (coil-off, then straight arms) linked by continuity of
$(\omega, \alpha, \dot\alpha)$ at the free switch time $\alpha = -\pi/2$;

$$
\omega \ge \omega_{{min}} = {_number(_value(p, "omega_min"), "rad/s")}, \qquad
0 \le M \le M_{{max}} = {_number(_value(p, "torque_bound"), torque_unit)}, \qquad
|\dot\alpha| \le {_number(ocp.get("alpha_dot_bound", 10.0), "rad/s")}
$$

$$
\alpha(t_f) = 0, \quad \dot\alpha(t_f) = 0, \quad
\omega(t_f) = \omega_f = {_number(_value(p, "omega_f"), "rad/s")}, \quad t_f = {t_f}
$$

"""


def _physics(data: dict[str, Any]) -> str:
    law = data.get("law", {})
    name = law.get("name", "none")
    values = ", ".join(
        f"{key} = {value}"
        for key, value in law.items()
        if key != "name" and not isinstance(value, dict)
    )
    wrappers = [key for key, value in law.items() if isinstance(value, dict)]
    formula = LAWS.get(name, r"M = M(\omega, t)")
    text = f"**Feedback law** `{name}`:\n\n$$\n{formula}\n$$\n"
    if values:
        text += f"\n\nwith {values}"
    if wrappers:
        text += f"; wrapped by {', '.join(wrappers)}"
    end = data.get("simulation", {}).get("t_end")
    if end is not None:
        text += f"\n\nSimulated until $t = {_number(end, 's')}$."
    return text


def _code(expression: Any) -> str:
    return f"`{expression}`"


def _benchmark(data: dict[str, Any]) -> str:
    lines = [f"**{data.get('name', 'problem')}**: {data.get('description', '')}"]
    for phase in data.get("phase", []):
        lines.append(
            f"\n**Phase {phase.get('name', '')}**, t from {phase.get('initial_time')} "
            f"to {phase.get('final_time')}"
        )
        for state, rhs in phase.get("dynamics", {}).items():
            lines.append(f"- $\\dot{{{state}}}$ = {_code(rhs)}")
        if "lagrange" in phase:
            lines.append(f"- running cost $L$ = {_code(phase['lagrange'])}")
        for name, spec in {**phase.get("states", {}), **phase.get("controls", {})}.items():
            spec = spec if isinstance(spec, dict) else {}
            bounds = {key: value for key, value in spec.items() if key != "scale"}
            lines.append(f"- {name}: {bounds or 'free'}")
        for item in phase.get("path", []):
            lines.append(f"- path constraint {_code(item)}")
    objective = data.get("objective", {})
    if objective:
        lines.append(f"\n**Objective**: {objective}")
    for item in data.get("boundary", []):
        lines.append(f"- boundary {_code(item)}")
    return "\n".join(lines)


def case_equations(data: dict[str, Any]) -> str:
    """Markdown (LaTeX between ``$``) for the model, cost and constraints of a case."""
    kind = case_kind(data)
    if kind == "benchmark-ocp":
        return _benchmark(data)
    if kind == "web-ocp":
        return _dynamics(data) + _web_ocp(data)
    return _dynamics(data) + "\n" + _physics(data)
