/* tools/common/gnuplot.h - which gnuplot the tools run (`zk calibrate
 * --plots`, `zk job draw`): one rule for both. */
#ifndef ZK_TOOLS_COMMON_GNUPLOT_H
#define ZK_TOOLS_COMMON_GNUPLOT_H

/* The name asked for: $ZK_GNUPLOT when set and not empty, else "gnuplot". */
const char *zk_gnuplot_name(void);

/* zk_gnuplot_name() when it is runnable: a path (it has a '/') checked as
 * it is, a name looked up on PATH (/usr/bin:/bin without PATH); NULL when
 * it is not (the caller says which of the two, see the name). */
const char *zk_gnuplot_find(void);

#endif
