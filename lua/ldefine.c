/* ldefine.c - placeholder, being written */
