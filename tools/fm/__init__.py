"""Forward-model lab tools: synthetic data, fitting, the 50-step and range tests, Fig. 5, make models."""
