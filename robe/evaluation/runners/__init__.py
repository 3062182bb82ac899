"""One runner per evaluated method (``robe.evaluation.methods``): one method on one settled
scene, planned, executed and scored into one record. ``common`` holds what they share."""
