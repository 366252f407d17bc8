#pragma once
// `wedgeshift gradient SCENARIO --wrt P1,P2,... [--metrics M1,...] [--set K=V ...] [--json]
//  [--fd-steps h1,h2,...]` (issue 7): each metric's value and its exact gradient with respect
// to the parameters (per key unit), from one run with CVODES forward sensitivities
// (core/sim/gradient.h). A metric that is not differentiable (a count, a peak flat over
// samples) is reported so, with no number. --fd-steps adds central finite differences at
// those relative steps (the step study of docs/gradients.md).
#include <functional>

#include <CLI/CLI.hpp>

namespace wedgeshift {

// Adds the subcommand; the returned function runs it when it was selected and returns the exit
// code, or -1 when the subcommand was not on the command line.
std::function<int()> AddGradientCommand(CLI::App& app);

}  // namespace wedgeshift
