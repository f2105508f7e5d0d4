/* tools/wall/study_exec.h - `zk wall --accel K` (SPEC 13): the executed
 * time of a cycle's joint path beside criterion 1, a_i = K v_i on every
 * axis whose model has no amax (the model's amax where it has one), and the
 * extra columns and JSON members of the study's report. zk_wall.c runs the
 * chains and calls these hooks. */
#ifndef ZK_TOOLS_WALL_STUDY_EXEC_H
#define ZK_TOOLS_WALL_STUDY_EXEC_H

#include <stdio.h>
#include "zednik/zednik.h"

/* The executed time of a cycle's path (resp->path, n_path points) for the
 * request r it answers (the plan of r says which points are entry points;
 * every point is taken as answered, an infeasible one at the joints the
 * path holds for it). 0 on success; else -1 with msg naming the axis. */
int zk_exec_cycle(const zk_model_t *m, const zk_request_t *r, const double (*path)[ZK_NJ], int n_path,
                  double k, double *time, char *msg, size_t msglen);

/* The table's extra header columns, and a row's values (the executed
 * times of both chains and their change), each with a leading space. */
void zk_exec_header(FILE *out);
void zk_exec_row(FILE *out, double exec_b, double exec_o);

/* `, "key": v` members for a cycle or the total (%.17g, null if not
 * finite); the total also names the factor. */
void zk_exec_json_cycle(FILE *f, double exec_b, double exec_o);
void zk_exec_json_total(FILE *f, double k, double exec_b, double exec_o);

#endif
