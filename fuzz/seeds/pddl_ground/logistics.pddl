; A small logistics domain: trucks drive within a city, an airplane flies between airports.
(define (domain logistics)
  (:requirements :strips :typing)
  (:types truck airplane - vehicle package vehicle - physobj airport - location location city)
  (:predicates (in-city ?l - location ?c - city) (at ?o - physobj ?l - location) (in ?p - package ?v - vehicle))
  (:action load
    :parameters (?p - package ?v - vehicle ?l - location)
    :precondition (and (at ?v ?l) (at ?p ?l))
    :effect (and (not (at ?p ?l)) (in ?p ?v)))
  (:action unload
    :parameters (?p - package ?v - vehicle ?l - location)
    :precondition (and (at ?v ?l) (in ?p ?v))
    :effect (and (not (in ?p ?v)) (at ?p ?l)))
  (:action drive
    :parameters (?t - truck ?from ?to - location ?c - city)
    :precondition (and (at ?t ?from) (in-city ?from ?c) (in-city ?to ?c))
    :effect (and (not (at ?t ?from)) (at ?t ?to)))
  (:action fly
    :parameters (?a - airplane ?from ?to - airport)
    :precondition (at ?a ?from)
    :effect (and (not (at ?a ?from)) (at ?a ?to))))

;;PROBLEM
(define (problem logistics-2cities)
  (:domain logistics)
  (:objects c1 c2 - city p1-post - location a1 a2 - airport t1 t2 - truck plane - airplane pkg - package)
  (:init (in-city p1-post c1) (in-city a1 c1) (in-city a2 c2)
         (at t1 p1-post) (at t2 a2) (at plane a2) (at pkg p1-post))
  (:goal (at pkg a2)))
