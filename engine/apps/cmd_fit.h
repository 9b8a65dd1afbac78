#pragma once
// `brisance fit` sub-command (DESIGN §7); argv[0] is "fit".
int cmd_fit(int argc, char** argv);
