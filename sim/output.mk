# Helpers shared by the sim readers/writers and the programs:
#   sim/ms_atomic_file.c  temp file + fsync + rename (every output file)
#   sim/ms_textfile.c     the file-input policy and line parsing of every reader (.tir, .veh, .cfg, checkpoint, node settings)
#   sim/ms_report.c       the turn and lane-change reports of steersim and steerplant
#   sim/ms_outdir.c       an output directory for one run at a time (lock, stale temp files)
SIM_SRCS += sim/ms_atomic_file.c sim/ms_report.c sim/ms_textfile.c sim/ms_outdir.c
#   sim/ms_cli.c          the command line: option tables, numbers, one message format
SIM_SRCS += sim/ms_cli.c
#   sim/ms_front_html.c   the front's report page (inline SVG, sortable table, its own check) and plot
SIM_SRCS += sim/ms_front_html.c
