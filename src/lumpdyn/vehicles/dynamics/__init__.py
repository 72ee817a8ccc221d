"""What a built vehicle does: modes named and analysed, damped modes, model FRFs, mode-shape pictures."""
