"""The problem of a case as equations: paragraphs of text and LaTeX formulas (drawn as MathML,
:mod:`app.mathml`), with the case's own values and names as separate pieces.

The dynamics are those implemented in :mod:`workbench.spinweb.hub_coiled` (thesis Eqs. 3.39–3.43)
and :mod:`workbench.spinweb.spool_coiled` (Eqs. 3.34–3.35); the web OCP's cost and constraints
are those built by :func:`workbench.spinweb.ocp.web_ocp`; a benchmark OCP shows its own
expressions as written in its case file.  Text from a case file is never LaTeX: numbers are
formatted here, other values go into formulas through :func:`app.mathml.tex_text` and into the
text as plain strings or code.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Any

from workbench.spinweb.case import WEB_OCP_KINDS

from .casework import case_kind
from .mathml import tex_text


@dataclass(frozen=True)
class Math:
    """A LaTeX formula, in the line (``display`` False) or as a paragraph of its own."""

    tex: str
    display: bool = False


@dataclass(frozen=True)
class Bold:
    text: str


@dataclass(frozen=True)
class Code:
    text: str


Piece = str | Math | Bold | Code
Paragraph = tuple[Piece, ...]

_MARKS = re.compile(r"(\*\*.+?\*\*|\$.+?\$)", re.DOTALL)


def prose(template: str) -> Paragraph:
    """One of this module's own texts as pieces: ``**bold**`` and ``$formula$`` marked as in
    Markdown (never applied to text from a case file)."""
    pieces: list[Piece] = []
    for part in _MARKS.split(" ".join(template.split())):
        if part.startswith("**"):
            pieces.append(Bold(part[2:-2]))
        elif part.startswith("$"):
            pieces.append(Math(part[1:-1]))
        elif part:
            pieces.append(part)
    return tuple(pieces)


def display(tex: str) -> Paragraph:
    return (Math(" ".join(tex.split()), display=True),)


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


def _document(text: str) -> list[Paragraph]:
    """This module's own text (paragraphs split by blank lines, ``$$`` display formulas)."""
    paragraphs = [part.strip() for part in re.split(r"\n\s*\n", text) if part.strip()]
    return [display(part[2:-2]) if part.startswith("$$") else prose(part) for part in paragraphs]


def _value(table: dict[str, Any], name: str) -> Any:
    entry = table.get(name)
    return entry.get("value") if isinstance(entry, dict) else entry


def _number(value: Any, unit: str) -> str:
    """LaTeX for a value of the case: a number formatted here, anything else as escaped text."""
    if value is None:
        return r"\text{default}"
    try:
        # {\rm …}, not \mathrm{…}: latex2mathml drops \mathrm on a single letter (s → italic s)
        return rf"{float(value):.6g}\ {{\rm {unit}}}" if unit else f"{float(value):.6g}"
    except (TypeError, ValueError):
        return tex_text(value)


def _dynamics(data: dict[str, Any]) -> list[Paragraph]:
    kind = data.get("model", {}).get("kind", "hub-coiled")
    return _document(SPOOL_COILED if kind == "spool-coiled" else HUB_COILED)


def _written_terms(ocp: dict[str, Any]) -> list[Paragraph]:
    """The cost and constraints a web case writes in the expression language, as code."""
    terms: list[Paragraph] = []
    if "lagrange" in ocp:
        terms.append(("• running cost ", Math("L"), " = ", Code(str(ocp["lagrange"]))))
    if "mayer" in ocp:
        terms.append(("• end cost ", Code(str(ocp["mayer"]))))
    for kind in ("path", "boundary"):
        for item in ocp.get(kind, []):
            terms.append((f"• {kind} constraint ", Code(str(item))))
    return terms


def _web_ocp(data: dict[str, Any]) -> list[Paragraph]:
    p, ocp = data.get("parameters", {}), data.get("ocp", {})
    written = _written_terms(ocp)
    cost = r"J = \int_0^{t_f} M^2\,dt"
    if ocp.get("cost") == "torque-and-rate":
        weight = _number(ocp.get("rate_weight", 0.0), "")
        cost = rf"J = \int_0^{{t_f}} \big(M^2 + w(\omega-\omega_f)^2\big)\,dt, \quad w = {weight}"
    t_f = r"\text{free}" if ocp.get("free_final_time") else _number(_value(p, "final_time"), "s")
    torque_unit = r"N\,m"
    stated = [prose("**Cost and constraints** written in the case:"), *written]
    return [
        *(stated if written else [prose("**Cost** (Eq. 3.44):"), display(cost)]),
        prose(
            r"""**Constraints**: two phases (coil-off, then straight arms) linked by continuity of
            $(\omega, \alpha, \dot\alpha)$ at the free switch time $\alpha = -\pi/2$;"""
        ),
        display(
            rf"""\omega \ge \omega_{{min}} = {_number(_value(p, "omega_min"), "rad/s")}, \qquad
            0 \le M \le M_{{max}} = {_number(_value(p, "torque_bound"), torque_unit)}, \qquad
            |\dot\alpha| \le {_number(ocp.get("alpha_dot_bound", 10.0), "rad/s")}"""
        ),
        display(
            rf"""\alpha(t_f) = 0, \quad \dot\alpha(t_f) = 0, \quad
            \omega(t_f) = \omega_f = {_number(_value(p, "omega_f"), "rad/s")}, \quad t_f = {t_f}"""
        ),
    ]


def _physics(data: dict[str, Any]) -> list[Paragraph]:
    law = data.get("law", {})
    name = law.get("name", "none")
    values = ", ".join(
        f"{key} = {value}"
        for key, value in law.items()
        if key != "name" and not isinstance(value, dict)
    )
    wrappers = [key for key, value in law.items() if isinstance(value, dict)]
    formula = LAWS.get(name, r"M = M(\omega, t)")
    paragraphs = [(Bold("Feedback law"), " ", Code(str(name)), ":"), display(formula)]
    details: list[Piece] = [f"with {values}"] if values else []
    if wrappers:
        details.append(f"; wrapped by {', '.join(wrappers)}")
    if details:
        paragraphs.append(tuple(details))
    end = data.get("simulation", {}).get("t_end")
    if end is not None:
        paragraphs.append(("Simulated until ", Math(f"t = {_number(end, 's')}"), "."))
    return paragraphs


def _state_name(name: str) -> str:
    """A state's name in a formula: one ASCII letter as it is, any other name as text."""
    return name if re.fullmatch(r"[A-Za-z]", name) else tex_text(name)


def _benchmark(data: dict[str, Any]) -> list[Paragraph]:
    heading = (Bold(str(data.get("name", "problem"))), f": {data.get('description', '')}")
    paragraphs: list[Paragraph] = [heading]
    for phase in data.get("phase", []):
        paragraphs.append(
            (
                Bold(f"Phase {phase.get('name', '')}"),
                f", t from {phase.get('initial_time')} to {phase.get('final_time')}",
            )
        )
        for state, rhs in phase.get("dynamics", {}).items():
            dot = Math(rf"\dot{{{_state_name(str(state))}}}")
            paragraphs.append(("• ", dot, " = ", Code(str(rhs))))
        if "lagrange" in phase:
            paragraphs.append(("• running cost ", Math("L"), " = ", Code(str(phase["lagrange"]))))
        for name, spec in {**phase.get("states", {}), **phase.get("controls", {})}.items():
            spec = spec if isinstance(spec, dict) else {}
            bounds = {key: value for key, value in spec.items() if key != "scale"}
            paragraphs.append((f"• {name}: {bounds or 'free'}",))
        for item in phase.get("path", []):
            paragraphs.append(("• path constraint ", Code(str(item))))
    objective = data.get("objective", {})
    if objective:
        paragraphs.append((Bold("Objective"), f": {objective}"))
    for item in data.get("boundary", []):
        paragraphs.append(("• boundary ", Code(str(item))))
    return paragraphs


def case_equations(data: dict[str, Any]) -> list[Paragraph]:
    """The model, cost and constraints of a case as paragraphs of text and formulas."""
    kind = case_kind(data)
    if kind == "ocp":
        return _benchmark(data)
    if kind in WEB_OCP_KINDS:
        return _dynamics(data) + _web_ocp(data)
    return _dynamics(data) + _physics(data)
