#gae}
{at_}: {x0, step_the}
