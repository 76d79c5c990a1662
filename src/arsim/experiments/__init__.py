"""The paper's studies and other experiments: thin compositions of the simulator."""
