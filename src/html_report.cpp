// The design-review report page (html_report.hpp): sections, tables and figures as HTML.
#include "src/html_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/design/design.hpp"
#include "core/model/units.hpp"
#include "src/svg.hpp"

namespace rotorhq::cli {
namespace {

using svg::Escape;

constexpr const char* kStyle = R"css(
:root { --ink: #1d1d1d; --muted: #555; --line: #c9c9c9; --l1: #1b6e1b; --l2: #8a6100; --l3: #a11d1d; }
* { box-sizing: border-box; }
body { font-family: "DejaVu Sans", Helvetica, Arial, sans-serif; color: var(--ink); margin: 0 auto;
       max-width: 1180px; padding: 18px 26px 40px; line-height: 1.4; font-size: 14px; }
h1 { font-size: 24px; margin: 0 0 4px; }
h2 { font-size: 19px; border-bottom: 2px solid #333; padding-bottom: 3px; margin-top: 34px; }
h3 { font-size: 15px; margin: 18px 0 6px; }
p.lead, p.note { color: var(--muted); margin: 4px 0 10px; }
nav ol { columns: 3; margin: 8px 0; padding-left: 22px; }
table { border-collapse: collapse; margin: 8px 0 14px; font-size: 13px; }
caption { text-align: left; font-weight: bold; padding: 4px 0; }
th, td { border: 1px solid var(--line); padding: 3px 7px; vertical-align: top; }
th { background: #f0f0f0; text-align: left; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
tr.violated td.state, .bad { color: var(--l3); font-weight: bold; }
tr.active td.state { color: var(--l2); font-weight: bold; }
tr.satisfied td.state, .good { color: var(--l1); font-weight: bold; }
tr.off td { color: #888; }
.level1 { color: var(--l1); } .level2 { color: var(--l2); } .level3 { color: var(--l3); }
.charts { display: flex; flex-wrap: wrap; gap: 14px; }
figure { margin: 8px 0; }
figure.chart { width: calc(50% - 7px); border: 1px solid var(--line); padding: 4px; }
figure.chart svg { width: 100%; }
figcaption { font-size: 12px; color: var(--muted); padding: 2px 4px; }
svg { max-width: 100%; height: auto; font-family: "DejaVu Sans", Helvetica, Arial, sans-serif; }
.summary { display: flex; flex-wrap: wrap; gap: 8px 26px; padding: 8px 12px; border: 1px solid var(--line);
           background: #fafafa; margin: 10px 0; }
.summary div b { display: block; font-size: 12px; color: var(--muted); font-weight: normal; }
pre.data { display: none; }
@page { size: A4; margin: 12mm; }
@media print {
  body { max-width: none; padding: 0; font-size: 11px; }
  nav { display: none; }
  section { break-before: page; }
  section#overview, section#design { break-before: auto; }
  figure, tr, .summary { break-inside: avoid; }
  h2, h3 { break-after: avoid; }
  /* Two charts a page at a legible size (the screen's two columns would print at 5 pt). */
  figure.chart { width: 100%; text-align: center; }
  figure.chart svg { width: auto; max-width: 100%; height: 118mm; }
  figure.plot svg { width: 100%; height: auto; }
}
)css";

std::string Num(double v, int digits = 4) {
  if (!std::isfinite(v)) return "—";
  return fmt::format("{:.{}g}", v, digits);
}

// The start of a table up to its body: caption and column headers (HTML, not escaped).
std::string TableStart(const char* id, const char* caption,
                       std::initializer_list<const char*> columns) {
  std::string t = fmt::format("<table id=\"{}\">\n<caption>{}</caption>\n<thead><tr>", id, caption);
  for (const char* c : columns) t += fmt::format("<th scope=\"col\">{}</th>", c);
  return t + "</tr></thead>\n<tbody>\n";
}

std::string Td(const std::string& text, const std::string& cls = "") {
  return cls.empty() ? "<td>" + text + "</td>" : "<td class=\"" + cls + "\">" + text + "</td>";
}

// A section's start: its heading and, when given, the note under it.
void OpenSection(std::string& o, const char* id, const char* title, const char* note = nullptr) {
  o += fmt::format("<section id=\"{}\">\n<h2>{}</h2>\n", id, title);
  if (note) o += fmt::format("<p class=\"note\">{}</p>\n", note);
}

// A constraint state's symbol and word, and its CSS class.
struct StateText {
  const char* symbol;
  const char* css;
};
StateText StateOf(ui::ConstraintState s) {
  static const StateText kText[] = {{"✗ violated", "violated"},
                                    {"◆ active", "active"},
                                    {"✓ met", "satisfied"},
                                    {"? unknown", "unknown"}};
  return kText[static_cast<int>(s)];
}

// An inline figure of the SVG writer: without the XML declaration, labelled for assistive
// technology by its <title> and the figure's caption.
std::string InlineFigure(const svg::Figure& fig, const std::string& id,
                         const std::string& caption) {
  const std::string s =
      InlineSvg(svg::Render(fig),
                fmt::format("id=\"{}\" role=\"img\" aria-label=\"{}\"", id, Escape(fig.title)));
  return fmt::format(
      "<figure class=\"plot\" aria-describedby=\"{0}-cap\">\n{1}<figcaption "
      "id=\"{0}-cap\">{2}</figcaption>\n</figure>\n",
      id, s, Escape(caption));
}

void Overview(std::string& o, const ReportInput& in) {
  const ui::SummaryView& sm = in.snapshot.summary;
  o += "<section id=\"overview\">\n";
  o += fmt::format("<h1>{}</h1>\n", Escape(in.title));
  o += fmt::format(
      "<p class=\"lead\">rotorhq design-review report of <span id=\"case\">{0}</span> — made <time "
      "id=\"generated\" datetime=\"{1}\">{1}</time> by rotorhq <span "
      "id=\"version\">{2}</span></p>\n",
      Escape(in.case_label), Escape(in.generated), Escape(in.version));
  o += "<nav aria-label=\"Contents\"><ol>";
  for (const auto& [id, name] : std::initializer_list<std::pair<const char*, const char*>>{
           {"design", "Design"},
           {"charts", "ADS-33 charts"},
           {"constraints", "Constraints"},
           {"history", "Optimization history"},
           {"time-histories", "Manoeuvres"},
           {"modes", "Modes"},
           {"studies", "Studies"},
           {"provenance", "Provenance"}}) {
    o += fmt::format("<li><a href=\"#{}\">{}</a></li>", id, name);
  }
  o += "</ol></nav>\n";
  if (!sm.evaluated) {
    o += fmt::format("<p class=\"bad\" id=\"failure\">The design could not be evaluated: {}</p>\n",
                     Escape(sm.failure.empty() ? std::string("no evaluation") : sm.failure));
  }
  o += fmt::format(
      "<div class=\"summary\" id=\"summary\" data-evaluated=\"{}\" data-feasible=\"{}\" "
      "data-objective=\"{}\" data-control-effort=\"{}\" data-violation=\"{}\" data-phase=\"{}\" "
      "data-design-margin=\"{}\">\n",
      sm.evaluated ? "true" : "false", sm.feasible ? "true" : "false",
      sm.evaluated ? Exact(sm.objective) : "", sm.evaluated ? Exact(sm.control_effort) : "",
      sm.evaluated ? Exact(sm.violation) : "", Escape(sm.phase), Exact(sm.design_margin));
  if (sm.evaluated) {
    o += fmt::format("<div><b>Hard constraints</b>{}</div>",
                     sm.feasible ? "<span class=\"good\">✓ feasible</span>"
                                 : fmt::format("<span class=\"bad\">✗ infeasible, Σ g⁺ = {}</span>",
                                               Num(sm.violation)));
    o += fmt::format("<div><b>Control effort J</b>{} deg² s</div>", Num(sm.control_effort, 5));
    o += fmt::format("<div><b>Objective ({} phase)</b>{}{}</div>", Escape(sm.phase),
                     Num(sm.objective, 5),
                     sm.phase == "objective" ? " deg² s" : " (sum of violations)");
    std::string violated, off;
    for (const ui::ConstraintRow& r : in.snapshot.constraints) {
      if (!r.on) off += (off.empty() ? "" : ", ") + r.name;
      if (r.on && r.cls == ConstraintClass::kHard && r.state == ui::ConstraintState::kViolated)
        violated += (violated.empty() ? "" : ", ") + r.name;
    }
    if (!violated.empty())
      o += fmt::format("<div><b>Hard constraints violated</b><span class=\"bad\">✗ {}</span></div>",
                       Escape(violated));
    if (!sm.soft_unmet.empty())
      o += fmt::format("<div><b>Soft constraints not met</b><span class=\"bad\">✗ {}</span></div>",
                       Escape(sm.soft_unmet));
    if (!off.empty()) o += fmt::format("<div><b>Switched off</b>{}</div>", Escape(off));
    o += fmt::format("<div><b>Design margin</b>{:g} %</div>", 100 * sm.design_margin);
    o += fmt::format("<div><b>Gradients</b>{}</div>", Escape(in.gradient_methods));
    o += fmt::format("<div><b>Evaluation</b>{:.0f} ms</div>", 1e3 * sm.evaluation_seconds);
  } else {
    o += "<div><b>Hard constraints</b><span class=\"bad\">? not evaluated: every constraint is "
         "unknown</span></div>";
  }
  o += "</div>\n";
  o += fmt::format("<p class=\"note\" id=\"trim\">Trim: {}</p>\n", Escape(in.trim_summary));
  o += "</section>\n";
}

void DesignSection(std::string& o, const ReportInput& in) {
  OpenSection(o, "design", "Design");
  o += TableStart("design-table",
                  "Design variables (SI units), their side constraints and their change from the "
                  "session's start",
                  {"Variable", "Meaning", "Value", "Unit", "Lower bound", "Upper bound",
                   "At the start", "Change", "Note"});
  for (const ui::DesignRow& r : in.snapshot.design) {
    const double change = r.value - r.initial;
    const std::string pct =
        r.initial != 0 ? fmt::format(" ({:+.1f} %)", 100 * change / std::abs(r.initial)) : "";
    std::string note;
    if (r.coupled_frequency_per_rev)
      note =
          fmt::format("{} frequency {:.3f} /rev", r.frequency_label, *r.coupled_frequency_per_rev);
    if (r.frozen) note += std::string(note.empty() ? "" : "; ") + "frozen (held by the optimizer)";
    const double tol = 1e-9 * (r.upper - r.lower);  // an optimizer's bound is met to rounding
    const char* bound = r.value <= r.lower + tol   ? "at its lower bound"
                        : r.value >= r.upper - tol ? "at its upper bound"
                                                   : nullptr;
    if (bound) note += std::string(note.empty() ? "" : "; ") + bound;
    o += fmt::format(
        "<tr data-variable=\"{}\" data-value=\"{}\" data-initial=\"{}\" data-lower=\"{}\" "
        "data-upper=\"{}\"><th scope=\"row\">{} <small>({})</small></th>{}{}{}{}{}{}{}{}</tr>\n",
        Escape(r.name), Exact(r.value), Exact(r.initial), Exact(r.lower), Exact(r.upper),
        Escape(r.symbol), Escape(r.name), Td(Escape(r.description)), Td(Num(r.value, 6), "num"),
        Td(Escape(r.unit)), Td(Num(r.lower), "num"), Td(Num(r.upper), "num"),
        Td(Num(r.initial, 6), "num"),
        Td(change == 0 ? "unchanged" : fmt::format("{:+.4g}{}", change, pct), "num"),
        Td(Escape(note)));
  }
  o += "</tbody></table>\n</section>\n";
}

// The constraint row of `name`, or null.
const ui::ConstraintRow* RowOf(const ReportInput& in, const std::string& name) {
  for (const ui::ConstraintRow& r : in.snapshot.constraints)
    if (r.name == name) return &r;
  return nullptr;
}

void ChartsSection(std::string& o, const ReportInput& in) {
  OpenSection(o, "charts", "ADS-33 charts");
  // The charts read a response that settles; say so when the closed loop does not.
  std::string unstable;
  for (const ui::ConstraintRow& r : in.snapshot.constraints) {
    if (r.on && r.state == ui::ConstraintState::kViolated &&
        r.name.find("stability") != std::string::npos)
      unstable += (unstable.empty() ? "" : ", ") + r.name;
  }
  if (!unstable.empty()) {
    o += fmt::format(
        "<p class=\"bad\" id=\"unstable\">✗ The design is unstable ({} violated): its manoeuvres "
        "do "
        "not settle, and the chart points below describe a diverging response; read them with "
        "care.</p>\n",
        Escape(unstable));
  }
  o += "<div class=\"charts\">\n";
  for (std::size_t i = 0; i < in.snapshot.charts.size(); ++i) {
    const ui::ChartView& c = in.snapshot.charts[i];
    const std::string id = fmt::format("chart-{}", i);
    o += fmt::format("<figure class=\"chart\" id=\"fig-{}\" data-chart-id=\"{}\">\n", id,
                     Escape(c.chart.id));
    o += ChartSvg(c, id);
    std::string where = "no point: " + c.note;
    if (c.has_point) {
      where = fmt::format("{}, g = {:+.4f} to the Level 1 boundary",
                          c.level == 0                      ? std::string("no Level")
                          : c.level >= 2 && !c.chart.level2 ? std::string("not Level 1")
                                                            : fmt::format("Level {}", c.level),
                          c.g);
      // With a design margin the constraint is to the moved boundary: both are said.
      const ui::ConstraintRow* row =
          i < in.chart_constraints.size() ? RowOf(in, in.chart_constraints[i]) : nullptr;
      if (c.design_margin > 0 && row && std::isfinite(row->g)) {
        where += fmt::format(
            "; the constraint, to the boundary the {:g} % design margin moved: "
            "g = {:+.4f} {}",
            100 * c.design_margin, row->g, StateOf(row->state).symbol);
      }
    }
    o += fmt::format("<figcaption>{} ({}): {}{}</figcaption>\n</figure>\n", Escape(c.short_title),
                     Escape(c.chart.id), Escape(where),
                     c.chart.provisional() ? " — provisional data" : "");
  }
  o += "</div>\n";
  o += "<p class=\"note\">Each chart: the Level 1, 2 and 3 regions (named in the chart, Level 3 "
       "hatched; grey where the specification says nothing, left of the caps and beyond the "
       "boundaries' ends), the design (● Level 1, ▲ Level 2, ■ Level 3, ◇ no Level), the trail of "
       "the "
       "accepted history entries before it, and the perpendicular from the design to the Level 1 "
       "boundary whose length is the constraint value g of the paper's Eq. (3). The length is "
       "measured in the chart's scaled axes (each axis over its distance scale), so the "
       "perpendicular looks oblique where the drawn axes are not to that scale, and on a "
       "bandwidth chart it may end at the boundary's last point. Dashed boundaries are "
       "provisional (grade C) data.</p>\n</section>\n";
}

void ConstraintsSection(std::string& o, const ReportInput& in) {
  OpenSection(
      o, "constraints", "Constraints",
      "Classes: hard constraints must hold; soft ones are met when the hard ones allow; "
      "objective-class ones are weighted into the objective; check-only ones are shown, not "
      "optimized. ◆ active: within 0.02 of its boundary on the feasible side. A gradient "
      "marked * fell back to the full model in the step that made this design.");
  o += TableStart(
      "constraints-table",
      "Every constraint of the problem: g ≤ 0 is met (chart constraints: the scaled distance to "
      "the Level 1 boundary; stability: 1/s)",
      {"State", "Constraint", "Class", "Value", "g", "Margin", "Level", "Gradient", "Detail"});
  for (const ui::ConstraintRow& r : in.snapshot.constraints) {
    const std::string cls = r.on ? StateOf(r.state).css : "off";
    std::string detail = r.detail;
    if (const auto k = detail.find(" (e switches it on)"); k != std::string::npos)
      detail.erase(k, 19);
    const std::string unit = r.unit == "-" ? "" : " " + r.unit;
    // Only what the optimizer uses has a gradient.
    const std::string gradient =
        r.on && r.cls != ConstraintClass::kCheckOnly ? r.gradient : std::string("–");
    if (!r.fallback.empty()) detail += (detail.empty() ? "" : "; ") + ("fallback: " + r.fallback);
    std::string margin = r.margins;
    if (r.undefined_point) {
      margin = "n/a";  // g = +1 is the penalty of a metric with no point on the chart
    } else if (margin.empty() && std::isfinite(r.g)) {
      margin = fmt::format("{:+.4g}{}", -r.g, unit);
    }
    o += fmt::format(
        "<tr class=\"{}\" data-constraint=\"{}\" data-value=\"{}\" data-level=\"{}\" "
        "data-class=\"{}\" data-on=\"{}\">{}<th scope=\"row\">{}</th>{}{}{}{}{}{}{}</tr>\n",
        cls, Escape(r.name), Exact(r.g), r.level ? std::to_string(*r.level) : "", ToString(r.cls),
        r.on ? "true" : "false", Td(r.on ? StateOf(r.state).symbol : "– off", "state"),
        Escape(r.name), Td(r.on ? std::string(ToString(r.cls)) : "off"),
        Td(Escape(r.value_text), "num"),
        Td(std::isfinite(r.g) ? fmt::format("{:+.4f}{}", r.g, unit) : "—", "num"),
        Td(Escape(margin), "num"),
        Td(r.level ? fmt::format("<span class=\"level{0}\">Level {0}</span>", *r.level) : "—"),
        Td(Escape(gradient)), Td(Escape(detail)));
  }
  o += "</tbody></table>\n";
  o += "</section>\n";
}

void HistorySection(std::string& o, const ReportInput& in) {
  OpenSection(o, "history", "Optimization history");
  const auto& h = in.history;
  if (h.empty()) {
    o += "<p class=\"note\" id=\"history-empty\">No history yet: the session has not been "
         "evaluated or optimized (rotorhq optimize --session FILE, or r in the workbench).</p>\n";
    o += "</section>\n";
    return;
  }
  svg::Figure top;
  top.title = "Objective and maximum violation against history entry";
  top.caption = "accepted entries joined; rejected candidates as red crosses";
  top.columns = 2;
  top.panel_width = 540;
  top.panel_height = 300;
  top.id_prefix = "hist-";
  auto panel = [&](const std::string& title, const std::string& label, auto value) {
    svg::Plot p;
    p.title = title;
    p.x.label = "history entry";
    p.y.label = label;
    p.legend = false;
    svg::Series acc, rej;
    acc.marker = svg::Marker::kCircle;
    acc.marker_size = 3;
    rej.line = false;
    rej.marker = svg::Marker::kCross;
    rej.color = "#d62728";
    rej.filled = false;
    for (std::size_t k = 0; k < h.size(); ++k) {
      svg::Series& s = h[k].accepted ? acc : rej;
      s.x.push_back(static_cast<double>(k + 1));
      s.y.push_back(value(h[k]));
    }
    p.series = {acc, rej};
    return p;
  };
  top.panels.push_back(panel("Objective", "objective (phase's units)",
                             [](const IterationRecord& r) { return r.objective; }));
  top.panels.push_back(panel("Max. hard violation", "max(g, 0)",
                             [](const IterationRecord& r) { return r.max_violation; }));
  o +=
      InlineFigure(top, "history-objective",
                   fmt::format("{} history entries; the objective is the phase's (hard violations, "
                               "soft violations, or J in deg² s).",
                               h.size()));
  svg::Figure vars;
  vars.title = "Design variables against history entry";
  vars.columns = 3;
  vars.panel_width = 360;
  vars.panel_height = 230;
  vars.id_prefix = "histvar-";
  for (int i = 0; i < kNumDesignVariables; ++i) {
    const auto& info = DesignTable()[static_cast<std::size_t>(i)];
    vars.panels.push_back(panel(std::string(info.name),
                                info.unit == "-" ? "dimensionless" : std::string(info.unit),
                                [i](const IterationRecord& r) { return r.design[i]; }));
  }
  o += InlineFigure(vars, "history-design", "Each design variable in SI units.");
  o += TableStart("history-table", "History entries (the last 40)",
                  {"#", "k", "Kind", "Accepted", "Phase", "Objective", "J (deg² s)",
                   "Max. violation", "Gradient", "Note"});
  for (std::size_t k = h.size() > 40 ? h.size() - 40 : 0; k < h.size(); ++k) {
    const IterationRecord& r = h[k];
    o += fmt::format(
        "<tr data-entry=\"{}\" data-objective=\"{}\"><th "
        "scope=\"row\">{}</th>{}{}{}{}{}{}{}{}{}</tr>\n",
        k + 1, Exact(r.objective), k + 1, Td(std::to_string(r.k), "num"), Td(Escape(r.kind)),
        Td(r.accepted ? "✓ yes" : "✗ no"), Td(Escape(r.phase)), Td(Num(r.objective, 6), "num"),
        Td(Num(r.control_effort, 6), "num"), Td(Num(r.max_violation), "num"),
        Td(Escape(r.gradient_method)), Td(Escape(r.note)));
  }
  o += "</tbody></table>\n</section>\n";
}

svg::Figure ManoeuvreFigure(const ui::TimeHistoryView& t, const std::string& prefix) {
  svg::Figure f;
  f.title = fmt::format("{} manoeuvre: {}", t.maneuver == "roll" ? "Roll" : "Pitch", t.input);
  f.caption = t.overlay_label.empty()
                  ? t.primary_label
                  : t.primary_label + " (solid) and " + t.overlay_label + " (dashed)";
  f.columns = 3;
  f.panel_width = 370;
  f.panel_height = 260;
  f.id_prefix = prefix;
  for (const ui::TimeChannel& ch : t.channels) {
    svg::Plot p;
    p.title = ch.name + (!ch.overlay && !t.overlay_label.empty() ? " (full model only)" : "");
    p.x.label = "t (s)";
    p.y.label = ch.name + " (" + ch.unit + ")";
    p.legend = false;
    svg::Series a;
    a.x = ch.primary.t_s;
    a.y = ch.primary.y;
    a.color = "#1f77b4";
    p.series.push_back(a);
    if (ch.overlay) {
      svg::Series b;
      b.x = ch.overlay->t_s;
      b.y = ch.overlay->y;
      b.color = "#d62728";
      b.dashed = true;
      p.series.push_back(b);
    }
    f.panels.push_back(p);
  }
  return f;
}

void TimeHistorySection(std::string& o, const ReportInput& in) {
  OpenSection(o, "time-histories", "Manoeuvres: full model and low-order model");
  if (!in.overlay_note.empty())
    o += fmt::format("<p class=\"note\" id=\"overlay-note\">{}</p>\n", Escape(in.overlay_note));
  for (const ui::TimeHistoryView* t : {&in.roll, &in.pitch}) {
    if (t->channels.empty()) {
      o += fmt::format("<p class=\"note\">No {} manoeuvre: the design was not evaluated.</p>\n",
                       Escape(t->maneuver));
      continue;
    }
    o += InlineFigure(
        ManoeuvreFigure(*t, t->maneuver + "-"), "maneuver-" + t->maneuver,
        fmt::format("{}: {} (solid blue){}.", t->input, t->primary_label,
                    t->overlay_label.empty() ? "" : ", " + t->overlay_label + " (dashed red)"));
  }
  o += "</section>\n";
}

void ModesSection(std::string& o, const ReportInput& in) {
  OpenSection(o, "modes", "Modes of the closed loop about trim");
  if (in.modes.modes.empty()) {
    o += fmt::format(
        "<p class=\"note\">No modes: {}</p>\n</section>\n",
        Escape(in.modes.message.empty() ? "the design was not evaluated" : in.modes.message));
    return;
  }
  o +=
      TableStart("modes-table",
                 "Eigenvalues of the 34-state closed-loop linearization (one row per complex pair)",
                 {"Mode", "Stable", "Re λ (1/s)", "Im λ (rad/s)", "ω<sub>n</sub> (rad/s)",
                  "Frequency (/rev)", "Damping ζ", "Rotor group"});
  for (const Mode& m : in.modes.modes) {
    const double re = m.eigenvalue.real();
    const std::string group =
        m.rotor_group
            ? std::string(RotorGroupName(*m.rotor_group)) + (m.coupled ? " (coupled)" : "")
            : (m.participation_reliable ? "" : "not identified (defective basis)");
    o += fmt::format(
        "<tr data-mode=\"{}\" data-re=\"{}\" data-im=\"{}\" data-damping=\"{}\"><th "
        "scope=\"row\">{}</th>{}{}{}{}{}{}{}</tr>\n",
        Escape(m.name), Exact(m.eigenvalue.real()), Exact(std::abs(m.eigenvalue.imag())),
        Exact(m.damping_ratio), Escape(m.name),
        Td(re < 0    ? "<span class=\"good\">✓ stable</span>"
           : re == 0 ? "○ neutral (Re λ = 0)"
                     : "<span class=\"bad\">✗ unstable</span>"),
        Td(Num(m.eigenvalue.real(), 5), "num"), Td(Num(std::abs(m.eigenvalue.imag()), 5), "num"),
        Td(Num(m.natural_frequency_rad_s, 5), "num"), Td(Num(m.frequency_per_rev, 4), "num"),
        Td(Num(m.damping_ratio, 4), "num"), Td(Escape(group)));
  }
  o += "</tbody></table>\n</section>\n";
}

void StudiesSection(std::string& o, const ReportInput& in) {
  OpenSection(o, "studies", "Studies");
  if (in.studies.empty()) {
    o += "<p class=\"note\" id=\"studies-empty\">The session has no study (rotorhq study --session "
         "FILE ...).</p>\n";
  }
  for (const ReportStudy& s : in.studies) {
    o += fmt::format("<h3 data-study=\"{0}\">Study “{0}” ({1})</h3>\n", Escape(s.name),
                     Escape(s.kind));
    o += fmt::format("<p class=\"note\">Rows: {}</p>\n", Escape(s.csv));
    if (!s.facts.empty()) {
      o += "<ul>";
      for (const std::string& f : s.facts) o += "<li>" + Escape(f) + "</li>";
      o += "</ul>\n";
    }
    if (!s.svg.empty()) {
      o += fmt::format("<figure class=\"plot study\" aria-label=\"Study {}\">\n{}</figure>\n",
                       Escape(s.name), s.svg);
    } else {
      o += fmt::format("<p class=\"bad\">{}</p>\n", Escape(s.note));
    }
  }
  o += "</section>\n";
}

void ProvenanceSection(std::string& o, const ReportInput& in) {
  OpenSection(o, "provenance", "Provenance");
  o += fmt::format(
      "<p>Made by rotorhq {} at {} from {}. Specification data: {}. Grades: A digitized from the "
      "ADS-33E-PRF figures, B secondary digitization, C provisional (flagged wherever "
      "shown).</p>\n",
      Escape(in.version), Escape(in.generated), Escape(in.case_label),
      in.spec_file.empty() ? std::string("the built-in ADS-33 charts (data/specs/ads33-hover.json)")
                           : "the built-in charts with the session's spec file " +
                                 Escape(in.spec_file) + " merged over them");
  o += TableStart("spec-table", "Where each chart's boundaries come from",
                  {"Chart", "Title", "Grade", "Source"});
  for (const ReportSpecSource& s : in.spec) {
    o += fmt::format("<tr data-chart-id=\"{}\"><th scope=\"row\">{}</th>{}{}{}</tr>\n",
                     Escape(s.chart_id), Escape(s.chart_id), Td(Escape(s.title)),
                     Td(s.grade + (s.provisional ? " (provisional)" : "")), Td(Escape(s.source)));
  }
  o += "</tbody></table>\n";
  o += "<p class=\"note\">The evaluation below is what <code>rotorhq eval --json</code> gives for "
       "this session (machine-readable; not shown).</p>\n";
  // A JSON data block: no "<" at all (it occurs in JSON only inside strings, where \u003c is the
  // same character), so no "</script" or "<!--" can end or confuse it.
  std::string json;
  for (char ch : in.evaluation.dump())
    json += ch == '<' ? std::string("\\u003c") : std::string(1, ch);
  o += "<script type=\"application/json\" id=\"evaluation-json\">" + json + "</script>\n";
  o += "</section>\n";
}

}  // namespace

std::string_view ReportHead() {
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
         "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
         "<meta name=\"generator\" content=\"rotorhq";
}

std::string InlineSvg(std::string svg_document, const std::string& attributes) {
  if (svg_document.rfind("<?xml", 0) == 0) svg_document.erase(0, svg_document.find('\n') + 1);
  if (svg_document.rfind("<svg ", 0) == 0) svg_document.insert(5, attributes + " ");
  return svg_document;
}

std::string RenderReportHtml(const ReportInput& in) {
  std::string o;
  o.reserve(1 << 20);
  o += ReportHead();
  o += fmt::format(" {}\">\n", Escape(in.version));
  o += fmt::format("<title>{} — rotorhq design review</title>\n", Escape(in.title));
  o += "<style>" + std::string(kStyle) + "</style>\n</head>\n<body>\n";
  Overview(o, in);
  DesignSection(o, in);
  ChartsSection(o, in);
  ConstraintsSection(o, in);
  HistorySection(o, in);
  TimeHistorySection(o, in);
  ModesSection(o, in);
  StudiesSection(o, in);
  ProvenanceSection(o, in);
  o += "</body>\n</html>\n";
  return o;
}

}  // namespace rotorhq::cli
