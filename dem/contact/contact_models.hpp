#pragma once
// The contact sub-models a scene chooses from (docs/dem.md, "Contact sub-models"): each kind
// (normal, tangential, rolling, cohesion, lubrication) has named models, each with the pair
// history it keeps, the scene keys it reads and the line `run --explain` prints. The choice is
// made once, at start-up: Simulation instantiates one force kernel per combination
// (dispatch_models below) and the pair loop carries no test of which model is on.
#include <span>
#include <string_view>
#include <variant>
#include <vector>

namespace grainbridge::dem {

enum class NormalModel { hertz, hooke };
enum class RollingModel { none, epsd, epsd2 };
enum class CohesionModel { none, soulie, willett };

struct SubModel {
  std::string_view kind;     // "normal", "tangential", "rolling", "cohesion", "lubrication"
  std::string_view name;     // as the scene names it
  std::string_view history;  // what it keeps per contact between steps
  std::string_view keys;     // the scene keys it reads
  std::string_view explain;  // one line for run --explain
};

// The models one simulation runs with.
struct ModelChoice {
  NormalModel normal = NormalModel::hertz;
  RollingModel rolling = RollingModel::none;
  CohesionModel cohesion = CohesionModel::none;
  bool lubrication = false;
};

// Every sub-model the DEM has, kind by kind.
std::span<const SubModel> sub_models();
// The entry of one model; std::out_of_range for a name the kind does not have.
const SubModel& sub_model(std::string_view kind, std::string_view name);

// The registry entries of a choice, in kernel order: normal, tangential, rolling, cohesion,
// lubrication (the last only when on).
std::vector<const SubModel*> chosen_sub_models(const ModelChoice& choice);

std::string_view normal_model_name(NormalModel m);
std::string_view rolling_model_name(RollingModel m);
std::string_view cohesion_model_name(CohesionModel m);

// A run-time choice as a compile-time tag: Choice<V...>::of(v) holds Tag<v>, so std::visit over
// several choices instantiates one function per combination and calls the one chosen.
template <auto V>
struct Tag {
  static constexpr auto value = V;
};

template <auto... Vs>
struct Choice {
  using Variant = std::variant<Tag<Vs>...>;
  static Variant of(decltype((Vs, ...)) v) {
    Variant out;
    ((v == Vs ? (out = Tag<Vs>{}, true) : false) || ...);
    return out;
  }
};

using NormalChoice = Choice<NormalModel::hertz, NormalModel::hooke>;
using RollingChoice = Choice<RollingModel::none, RollingModel::epsd, RollingModel::epsd2>;
using CohesionChoice = Choice<CohesionModel::none, CohesionModel::soulie, CohesionModel::willett>;
using LubricationChoice = Choice<false, true>;

// f.template operator()<Normal, Rolling, Cohesion, Lubrication>() for the models chosen.
template <class F>
auto dispatch_models(NormalModel normal, RollingModel rolling, CohesionModel cohesion, bool lubrication,
                     F&& f) {
  return std::visit([&](auto n, auto r, auto c,
                        auto l) { return f.template operator()<n.value, r.value, c.value, l.value>(); },
                    NormalChoice::of(normal), RollingChoice::of(rolling), CohesionChoice::of(cohesion),
                    LubricationChoice::of(lubrication));
}

}  // namespace grainbridge::dem
