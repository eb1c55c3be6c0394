/* lplot.c - placeholder, being written */
