// `scenekb run SCENARIO`: a construction episode (perception/scenario.h) run as the robot
// runs it: every frame rendered by the synthetic camera, perceived by segmentation and
// LINE-MOD&HS, fed to the world model; the KB after each step (text), or after every frame
// (--json, with the truth of the table). --record writes the observations as the stream
// `scenekb replay` reads, so a rule edit can be tried on recorded perception; --out writes
// each step's KB as a picture (the paper's Fig. 3), JSON and DOT.
#pragma once

#include <memory>

#include "command.h"

namespace scenekb::cli {

std::unique_ptr<Command> run_command();

}  // namespace scenekb::cli
