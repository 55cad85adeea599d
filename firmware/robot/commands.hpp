#pragma once

namespace korevo::robot {

// `korevo-robot eval ...`; argv holds the arguments after "eval".
int eval_command(int argc, char** argv);

}  // namespace korevo::robot
