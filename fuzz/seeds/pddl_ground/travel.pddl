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

;;PROBLEM
(define (problem travel-5)
  (:domain travel)
  (:objects s x y z g - city)
  (:init (at s) (road s x) (road x y) (road y g) (road s z) (road z g) (road x g)
         (= (road-length s x) 2) (= (road-length x y) 2) (= (road-length y g) 2)
         (= (road-length s z) 1) (= (road-length z g) 7) (= (road-length x g) 6)
         (= (total-cost) 0))
  (:goal (and (at g) (visited z)))
  (:metric minimize (total-cost)))
