"""What an agent does without learning: the innate behaviours and the model choices that
shape them (each documented in its module and in docs/model.md).

* `follow`: the hard-coded follow-the-teacher network (paper section 5);
* `wander`: the wander behaviour of an agent with no active goal;
* `wall_reflex`: the turn away from a wall felt in front;
* `reflexes`: the consummatory reflexes (eat, drink, drop for a need);
* `exploration`: exploration noise, which motion outputs get it and how much;
* `arbitration`: which goal is in control, drives against the goal sequence;
* `untaught`: what an agent acts on in a conjunction nothing was taught to.
"""
