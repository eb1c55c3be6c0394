/* lhelp.c - placeholder, being written */
