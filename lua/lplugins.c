/* lplugins.c - placeholder, being written */
