// The KPI means of one loop or of the network over the evaluation window (paper section
// "Experimental Results") and their definitions: name (= the member's name and the result
// store's column), unit, meaning and reader.
#pragma once

#include <array>

#include "ncsmac/core/kpi.hpp"
#include "ncsmac/core/step.hpp"

namespace ncsmac {

// The KPIs' means over the evaluation window and the largest AoI in it, of one loop
// (LoopMetrics::means) or of the network (network_metrics).
struct KpiMeans {
  double mean_aoi = 0;
  double mean_mse = 0;
  double mean_nmse = 0;
  double mean_estimation_error_sq = 0;
  double mean_lqg_cost = 0;
  Step max_aoi = 0;
};

// The KpiMeans KPIs of a record that holds one: `means(record)` is its KpiMeans (a loop's or
// the network's). The network's value of a mean is the mean over loops, 1/(N·T) Σ_i Σ_t.
template <typename Record, const KpiMeans& (*means)(const Record&)>
inline constexpr std::array<Kpi<Record>, 6> kpi_means_kpis = {{
    {"mean_aoi", "steps",
     "mean age of information Δ[t] over the evaluation window (paper eqs. meanAoI, simAoI)",
     [](const Record& r) { return means(r).mean_aoi; }},
    {"mean_mse", "state²",
     "mean MSE(Δ[t]) = tr Σ_e(Δ[t]) of the estimate at its AoI (paper eqs. mse, simMSE)",
     [](const Record& r) { return means(r).mean_mse; }},
    {"mean_nmse", "1", "mean nMSE(Δ[t]), the MSE normalised by tr Σ (paper eq. normalizedMSE)",
     [](const Record& r) { return means(r).mean_nmse; }},
    {"mean_estimation_error_sq", "state²",
     "mean squared estimation error ‖x[t] − x̂[t]‖² the run produced",
     [](const Record& r) { return means(r).mean_estimation_error_sq; }},
    {"mean_lqg_cost", "xᵀQx", "mean LQG stage cost x[t]ᵀQx[t] + u[t]ᵀRu[t] (paper eq. simLQG)",
     [](const Record& r) { return means(r).mean_lqg_cost; }},
    {"max_aoi", "steps", "largest age of information Δ[t] in the evaluation window",
     [](const Record& r) { return means(r).max_aoi; }},
}};

namespace kpi_means_detail {
constexpr const KpiMeans& itself(const KpiMeans& means) { return means; }
}  // namespace kpi_means_detail

// The KPIs of a KpiMeans itself.
inline constexpr const auto& kKpiMeansKpis = kpi_means_kpis<KpiMeans, &kpi_means_detail::itself>;

}  // namespace ncsmac
