; Negative preconditions and goals: a switch can be pressed only while its lamp is off, a
; breaker must be off to swap a bulb.
(define (domain lights)
  (:requirements :strips :typing :negative-preconditions)
  (:types lamp)
  (:constants main - lamp)
  (:predicates (lit ?l - lamp) (broken ?l - lamp) (breaker-on))
  (:action switch-on
    :parameters (?l - lamp)
    :precondition (and (not (lit ?l)) (not (broken ?l)) (breaker-on))
    :effect (lit ?l))
  (:action switch-off
    :parameters (?l - lamp)
    :precondition (lit ?l)
    :effect (not (lit ?l)))
  (:action breaker-down
    :parameters ()
    :precondition (breaker-on)
    :effect (not (breaker-on)))
  (:action breaker-up
    :parameters ()
    :precondition (not (breaker-on))
    :effect (breaker-on))
  (:action replace-bulb
    :parameters (?l - lamp)
    :precondition (and (broken ?l) (not (breaker-on)) (not (lit ?l)))
    :effect (not (broken ?l))))

;;PROBLEM
(define (problem lights-2)
  (:domain lights)
  (:objects hall desk - lamp)
  (:init (breaker-on) (broken main) (lit desk))
  (:goal (and (lit main) (not (lit desk)) (or (lit hall) (not (breaker-on))))))
