; Action costs: roads have lengths given as a function of the two cities; a taxi costs a flat 9.
(define (domain travel)
  (:requirements :strips :typing :action-costs)
  (:types city)
  (:predicates (at ?c - city) (road ?a ?b - city) (visited ?c - city))
  (:functions (total-cost) - number (road-length ?a ?b - city) - number)
  (:action drive
    :parameters (?a ?b - city)
    :precondition (and (at ?a) (road ?a ?b))
    :effect (and (not (at ?a)) (at ?b) (visited ?b) (increase (total-cost) (road-length ?a ?b))))
  (:action taxi
    :parameters (?a ?b - city)
    :precondition (at ?a)
    :effect (and (not (at ?a)) (at ?b) (visited ?b) (increase (total-cost) 9))))
