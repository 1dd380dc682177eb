// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// JSON of the result structs — a wheel case's summary, a bed's report and its layers, a
/// triaxial result, the settle benchmark — as nlohmann `to_json` / `from_json`, so `json j = r;`
/// writes one and `j.get<T>()` reads it back. Each struct's field list is written once, in
/// results_json.cpp: a JSON key is the member's name (so a file, its reader and the struct cannot
/// drift apart), and a key missing on reading keeps the member's default (files from older builds
/// lack the newer fields). A key that is present with the wrong type throws nlohmann's type_error.
///
/// The functions live in each struct's own namespace, where nlohmann's lookup (ADL) finds them;
/// they are defined here, in studies/, because only studies/ reads or writes JSON.
#include <nlohmann/json.hpp>

#include "bed/prepare.hpp"
#include "bed/triaxial.hpp"
#include "studies/bench/bench_settle.hpp"
#include "studies/bench/bench_wheel.hpp"
#include "studies/run/wheel_study.hpp"
#include "wheel/rig.hpp"

namespace interlock::wheel {
void to_json(nlohmann::json& j, const Summary& s);
void from_json(const nlohmann::json& j, Summary& s);
}  // namespace interlock::wheel

namespace interlock::bed {
void to_json(nlohmann::json& j, const LayerReport& r);
void from_json(const nlohmann::json& j, LayerReport& r);
void to_json(nlohmann::json& j, const BedReport& r);
void from_json(const nlohmann::json& j, BedReport& r);
/// Without the curve (written as CSV beside it).
void to_json(nlohmann::json& j, const TriaxialResult& r);
void from_json(const nlohmann::json& j, TriaxialResult& r);
}  // namespace interlock::bed

namespace interlock {
void to_json(nlohmann::json& j, const World::Profile& p);
void from_json(const nlohmann::json& j, World::Profile& p);
}  // namespace interlock

namespace interlock::studies {
/// The summary's fields and the run's cost (grains, steps, wall_s, peak_rss_mb) in one object.
void to_json(nlohmann::json& j, const CaseResult& r);
void from_json(const nlohmann::json& j, CaseResult& r);
void to_json(nlohmann::json& j, const SettleBenchResult& r);
void from_json(const nlohmann::json& j, SettleBenchResult& r);
void to_json(nlohmann::json& j, const WheelBenchResult& r);
void from_json(const nlohmann::json& j, WheelBenchResult& r);
}  // namespace interlock::studies
