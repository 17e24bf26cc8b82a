naçö≈ﬂn1vehover the input size cap_m: ~
