"""The experiments with the drives on (paper sections 3 and 6): survival beside learning.

* `building`: the wall built while hunger and thirst rise (what the drives did in a run);
* `interrupted`: a learner that gets hungry while it watches, leaves the teacher to eat and
  learns the rest of the sequence out of order;
* `vicarious`: a learner that watched another agent grin and grimace values what it saw.
"""
