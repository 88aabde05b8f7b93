int dp_probe() { return 0; }
