% Blocks-world planning for clingo over the facts `scenekb state --format asp` and kb::to_asp
% write (object/1, color/2, in_scene/1, on/2, on_table/1, clear/1, holding/1, handempty).
% The actions are the world model's (WorldModel::act): pick(X), place_on(X, Y),
% place_on_table(X). A goal is given by colour, as the paper's structures are:
%   goal_on(red, green).  goal_on(green, blue).  goal_on_table(blue).
% The plan is the shortest within the horizon n: `act(T, A)` for T = 1, 2, ...
%   clingo blocksworld.lp state.lp goal.lp -c n=8
#const n = 8.
time(0..n).
step(1..n).

block(X) :- in_scene(X).
block(X) :- holding(X).

% The state at 0 is the KB's.
on(X, Y, 0) :- on(X, Y), block(X), block(Y).
on_table(X, 0) :- on_table(X), block(X).
holding(X, 0) :- holding(X).

covered(Y, T) :- on(_, Y, T).
held(T) :- holding(_, T).
clear(X, T) :- block(X), time(T), not covered(X, T), not holding(X, T).
empty(T) :- time(T), not held(T).

% At most one action a step, and no step without one before a step with one.
{ act(T, pick(X)) : block(X);
  act(T, place_on(X, Y)) : block(X), block(Y), X != Y;
  act(T, place_on_table(X)) : block(X) } 1 :- step(T).
acted(T) :- act(T, _).
:- acted(T), step(T), T > 1, not acted(T - 1).

% Preconditions, on the state before the step.
:- act(T, pick(X)), not clear(X, T - 1).
:- act(T, pick(X)), not empty(T - 1).
:- act(T, place_on(X, Y)), not holding(X, T - 1).
:- act(T, place_on(X, Y)), not clear(Y, T - 1).
:- act(T, place_on_table(X)), not holding(X, T - 1).

% Effects, and what stays.
holding(X, T) :- act(T, pick(X)).
on(X, Y, T) :- act(T, place_on(X, Y)).
on_table(X, T) :- act(T, place_on_table(X)).
moved(X, T) :- act(T, pick(X)).
placed(X, T) :- act(T, place_on(X, _)).
placed(X, T) :- act(T, place_on_table(X)).
on(X, Y, T) :- on(X, Y, T - 1), step(T), not moved(X, T).
on_table(X, T) :- on_table(X, T - 1), step(T), not moved(X, T).
holding(X, T) :- holding(X, T - 1), step(T), not placed(X, T).

% The goal, by colour, at the horizon, with the hand empty.
on_colors(A, B) :- on(X, Y, n), color(X, A), color(Y, B).
table_color(A) :- on_table(X, n), color(X, A).
:- goal_on(A, B), not on_colors(A, B).
:- goal_on_table(A), not table_color(A).
:- held(n).

#minimize { 1, T : acted(T) }.
#show act/2.
