// The reproduction report: one self-contained HTML file (inline CSS, inline SVG plots, no
// script, nothing loaded from anywhere) with the paper's figures and numbers beside ours,
// built from a reproduction's JSON (reproduction_to_json with detail) and its figure data
// (reproduction_figures). Pure functions: no files, no service.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "jobs/reproduction/paper_reference.hpp"

namespace porodem {

// The figures, each one <figure> holding exactly one <svg>, in this order:
//   fig-stress-strain   Figs. 2 and 9: sigma_y against eps_y per rate, every saturation
//                        (first seed), with the paper's f_t, E and strain-at-peak range;
//   fig-strength        Fig. 10: f_t against alpha_q per rate (mean, seed spread, each
//                        seed), mu_q halved, and the paper's dry and saturated strengths;
//   fig-pressure        Fig. 16: mean pore pressure against eps_y (wet cases), with the
//                        paper's figures and P0;
//   fig-cracks          Figs. 3-6, 11-14: broken bonds (macro-crack darker), notches;
//   fig-spread          f_t of every seed per tension case against the paper's 2.70 MPa.
// Then the rows with verdicts, the verdict rule, the model version and solver identity.
std::string reproduction_report_html(const nlohmann::json& reproduction, const nlohmann::json& figures,
                                     const nlohmann::json& reference = paper_reference());

// The rows as a Markdown table (figure, case, paper, ours with the seed spread, difference,
// verdict) under a line naming the reproduction, its seeds, the version and the solver
// identity; rows not run are counted, not listed. What docs/VALIDATION.md takes from a full
// reproduction (`porodem reproduce` writes it as DIR/rows.md).
std::string reproduction_rows_markdown(const nlohmann::json& reproduction);

}  // namespace porodem
