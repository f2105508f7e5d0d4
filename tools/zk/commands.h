/* tools/zk/commands.h - the subcommands of zk, one function each. */
#ifndef ZK_TOOLS_COMMANDS_H
#define ZK_TOOLS_COMMANDS_H

int zk_cmd_fk(int argc, char **argv);
int zk_cmd_ik(int argc, char **argv);
int zk_cmd_cond(int argc, char **argv);
int zk_cmd_model(int argc, char **argv);
int zk_cmd_intervals(int argc, char **argv);
int zk_cmd_loss(int argc, char **argv);
int zk_cmd_optimize(int argc, char **argv);
int zk_cmd_clearance(int argc, char **argv);
int zk_cmd_send(int argc, char **argv);
int zk_cmd_status(int argc, char **argv);
int zk_cmd_wall(int argc, char **argv);
int zk_cmd_calibrate(int argc, char **argv);
int zk_cmd_simulate(int argc, char **argv);
int zk_cmd_genposes(int argc, char **argv);

#endif
