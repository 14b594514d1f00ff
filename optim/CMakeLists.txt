# optim: objective functions and solver adapters (NLopt, Ceres, Ipopt, SUNDIALS).
