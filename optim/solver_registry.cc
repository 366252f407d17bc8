// The solver back-end registry (optim/solver_backend.h): the one list of back ends, and what is
// read from it: the name check, the help and docs text, whether a solver takes gradients.
#include <algorithm>

#include "core/common/error.h"
#include "core/common/parameter_path.h"
#include "optim/solver_backend.h"

// The registered back ends, one X(...) each, in the order the help and the messages list them.
// X(Foo) expects `const SolverBackend& FooBackend()` defined in the back end's own file.
#define WEDGESHIFT_SOLVER_BACKENDS(X) X(Auto) X(Ipopt) X(Nlopt)

namespace wedgeshift {
namespace optim_internal {

#define WEDGESHIFT_DECLARE_BACKEND(Name) const SolverBackend& Name##Backend();
WEDGESHIFT_SOLVER_BACKENDS(WEDGESHIFT_DECLARE_BACKEND)
#undef WEDGESHIFT_DECLARE_BACKEND

const std::vector<const SolverBackend*>& SolverBackends() {
#define WEDGESHIFT_BACKEND_ENTRY(Name) &Name##Backend(),
  static const std::vector<const SolverBackend*> all = {
      WEDGESHIFT_SOLVER_BACKENDS(WEDGESHIFT_BACKEND_ENTRY)};
#undef WEDGESHIFT_BACKEND_ENTRY
  return all;
}

namespace {

bool IsFamily(const SolverBackend& b) { return !b.name.empty() && b.name.back() == ':'; }

// "auto", "ipopt", "nlopt:<ALGORITHM> (e.g. nlopt:LN_BOBYQA)": one entry of the allowed list.
std::string Listed(const SolverBackend& b) {
  return IsFamily(b) ? b.pattern + " (e.g. " + b.example + ")" : b.name;
}

std::vector<const SolverBackend*> Allowed(bool nested_only) {
  std::vector<const SolverBackend*> out;
  for (const SolverBackend* b : SolverBackends())
    if (b->nestable || !nested_only) out.push_back(b);
  return out;
}

std::string HelpOf(bool nested_only) {
  const std::vector<const SolverBackend*> bs = Allowed(nested_only);
  std::string s;
  for (std::size_t i = 0; i < bs.size(); ++i) {
    const SolverBackend& b = *bs[i];
    s += i == 0 ? "" : i + 1 == bs.size() ? " or " : ", ";
    s += (IsFamily(b) ? b.pattern : b.name) + " (" + b.summary;
    if (IsFamily(b)) s += "; " + b.argument_kind + ": " + JoinList(b.arguments());
    s += ")";
  }
  return s;
}

}  // namespace

const SolverBackend* FindSolverBackend(const std::string& solver, std::string* argument) {
  for (const SolverBackend* b : SolverBackends()) {
    if (IsFamily(*b) ? solver.rfind(b->name, 0) == 0 : solver == b->name) {
      if (argument) *argument = IsFamily(*b) ? solver.substr(b->name.size()) : std::string();
      return b;
    }
  }
  return nullptr;
}

}  // namespace optim_internal

void CheckSolverNameAt(const std::string& where, const std::string& solver, bool allow_auto) {
  using namespace optim_internal;
  std::string argument;
  const SolverBackend* b = FindSolverBackend(solver, &argument);
  if (b == nullptr || (!allow_auto && !b->nestable)) {
    std::vector<std::string> listed;
    for (const SolverBackend* a : Allowed(!allow_auto)) listed.push_back(Listed(*a));
    throw InputError(where + ": '" + solver + "' is not a solver; allowed: " + JoinList(listed));
  }
  if (!b->arguments) return;
  const std::vector<std::string> names = b->arguments();
  if (std::find(names.begin(), names.end(), argument) == names.end())
    throw InputError(where + ": '" + solver + "' is not a solver: unknown " + b->argument_kind +
                     DidYouMean(argument, names) + "; allowed: " + JoinList(names));
}

std::vector<std::string> SolverNames(bool nested_only) {
  std::vector<std::string> out;
  for (const optim_internal::SolverBackend* b : optim_internal::Allowed(nested_only)) {
    if (!b->arguments) {
      out.push_back(b->name);
      continue;
    }
    for (const std::string& a : b->arguments()) out.push_back(b->name + a);
  }
  return out;
}

const std::string& SolverNamesHelp(bool nested_only) {
  static const std::string all = optim_internal::HelpOf(false);
  static const std::string nested = optim_internal::HelpOf(true);
  return nested_only ? nested : all;
}

std::size_t SolverBudget(const OptimOptions& o, std::size_t num_variables) {
  const optim_internal::SolverBackend* b = optim_internal::FindSolverBackend(o.solver, nullptr);
  if (b == nullptr) throw InputError("--solver " + o.solver + ": not a solver");
  return b->budget(o, num_variables);
}

std::string SolverNoteWithoutGradients(const std::string& solver) {
  const optim_internal::SolverBackend* b = optim_internal::FindSolverBackend(solver, nullptr);
  return b ? b->without_gradients : std::string();
}

bool SolverTakesGradients(const std::string& solver) {
  std::string argument;
  const optim_internal::SolverBackend* b = optim_internal::FindSolverBackend(solver, &argument);
  return b != nullptr && b->takes_gradients && b->takes_gradients(argument);
}

}  // namespace wedgeshift
